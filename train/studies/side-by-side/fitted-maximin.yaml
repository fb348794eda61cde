# The side by side of issue 35, fitted learner, maximin backup as designed (gamma_safe 0.995 a step,
# train/studies/safe-backup/design-maximin.yaml): train/learned.yaml on the paper world, fresh seeds
# 50-54, with and without the constants' routes in the store, 10 cells of 1000 trials.
#   pmrobot sweep train/studies/side-by-side/fitted-maximin.yaml
name: side-by-side-fitted-maximin
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 50-54
grid:
  learner.safe_backup: [maximin]
  learner.gamma_safe: [0.995]
  learner.constant_trials: [false, true]
