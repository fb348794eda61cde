# The side by side of issue 35, online learner, sum backup: train/learned-online.yaml (the paper's
# learner) on the paper world, fresh seeds 50-54, with and without the constants' routes
# (learner.constant_trials), 10 cells of 1000 trials. The maximin arms: online-maximin.yaml.
#   pmrobot sweep train/studies/side-by-side/online.yaml
name: side-by-side-online
worlds: [../../../worlds/paper.yaml]
configs: [../../learned-online.yaml]
seeds: 50-54
grid:
  learner.safe_backup: [sum]
  learner.constant_trials: [false, true]
