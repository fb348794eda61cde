# Issue 42's round 2, 'r2-nets-gamma-heads': the same with a head per torque pair
# train/learned.yaml on the paper world, design seeds 100-104.
#   pmrobot sweep train/studies/learner-arms/r2-nets-gamma-heads.yaml --out runs/arms-r2-nets-gamma-heads
name: arms-r2-nets-gamma-heads
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.fit_shared: [false]
  learner.gamma_safe: [0.99]
  learner.fit_net: [heads]
