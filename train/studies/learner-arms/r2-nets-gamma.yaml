# Issue 42's round 2, 'r2-nets-gamma': one network per objective (cross-criticism kept) with safe's discount 0.99: the two arms that lifted safe and keep the paper's method
# train/learned.yaml on the paper world, design seeds 100-104.
#   pmrobot sweep train/studies/learner-arms/r2-nets-gamma.yaml --out runs/arms-r2-nets-gamma
name: arms-r2-nets-gamma
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.fit_shared: [false]
  learner.gamma_safe: [0.99]
