# The safe objective's backup, design on seeds 100-109 of the paper world (ten, not three: safe's spread
# over seeds is twice its 0.5 m margin). This file: the landed sum backup, with and without the constants'
# episodes in the store from the start (learner.constant_trials). design-maximin.yaml: the same with the
# maximin (safety Bellman) backup. Together 40 cells of 1000 trials.
#   pmrobot sweep train/studies/safe-backup/design-sum.yaml && pmrobot report runs/safe-backup-sum
name: safe-backup-sum
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-109
grid:
  learner.constant_trials: [false, true]
