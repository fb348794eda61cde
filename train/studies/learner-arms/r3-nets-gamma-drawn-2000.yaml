# Issue 42's round 3, 'r3-nets-gamma-drawn-2000': the same with 2000 trials (about 330k env steps,
# against the 900k of three PPOs at 300k): does safe steady with the budget, as PPO's does from 150k
# steps on? train/learned.yaml on the paper world, design seeds 100-104.
#   pmrobot sweep train/studies/learner-arms/r3-nets-gamma-drawn-2000.yaml --out runs/arms-r3-nets-gamma-drawn-2000
name: arms-r3-nets-gamma-drawn-2000
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
trials: 2000
grid:
  learner.fit_shared: [false]
  learner.gamma_safe: [0.99]
  learner.fit_targets: [drawn]
