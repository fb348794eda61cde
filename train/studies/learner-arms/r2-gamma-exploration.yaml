# Issue 42's round 2, 'r2-gamma-exploration': the two arms that lifted safe alone, together: safe's discount 0.99 and DQN's exploration
# train/learned.yaml on the paper world, design seeds 100-104.
#   pmrobot sweep train/studies/learner-arms/r2-gamma-exploration.yaml --out runs/arms-r2-gamma-exploration
name: arms-r2-gamma-exploration
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.gamma_safe: [0.99]
  learner.epsilon_start: [1.0]
  learner.epsilon_end: [0.05]
  learner.epsilon_fraction: [0.3]
  learner.random_trials: [false]
