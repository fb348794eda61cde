# The side by side of issue 35, fitted learner, sum backup: train/learned.yaml (the landed recipe) on
# the paper world, fresh seeds 50-54, with and without the constants' routes in the store
# (learner.constant_trials), 10 cells of 1000 trials. The maximin arms: fitted-maximin.yaml.
#   pmrobot sweep train/studies/side-by-side/fitted.yaml
name: side-by-side-fitted
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 50-54
grid:
  learner.safe_backup: [sum]
  learner.constant_trials: [false, true]
