# Issue 42's arm 'exploration': DQN's exploration: epsilon 1.0 to 0.05 over the first 30 % of the trials, no random trials
# train/learned.yaml on the paper world, design seeds 100-104, one change alone.
#   pmrobot sweep train/studies/learner-arms/exploration.yaml --out runs/arms-exploration
name: arms-exploration
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.epsilon_start: [1.0]
  learner.epsilon_end: [0.05]
  learner.epsilon_fraction: [0.3]
  learner.random_trials: [false]
