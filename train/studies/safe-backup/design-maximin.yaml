# The safe objective's backup, design on seeds 100-109 of the paper world: the maximin (safety Bellman)
# backup on the step's margin (the distance from danger capped at 3 m, -1 on a contact begun or a run cut
# off by the time limit), discounted at 0.995 a step as in the issue's check, with and without the
# constants' episodes in the store from the start. The sum's arms are design-sum.yaml.
#   pmrobot sweep train/studies/safe-backup/design-maximin.yaml && pmrobot report runs/safe-backup-maximin
name: safe-backup-maximin
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-109
grid:
  learner.safe_backup: [maximin]
  learner.gamma_safe: [0.995]
  learner.constant_trials: [false, true]
