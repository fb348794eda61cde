# The side by side of issue 35, online learner, maximin backup at gamma_safe 0.995 a step (as the fitted
# learner's design chose): train/learned-online.yaml on the paper world, fresh seeds 50-54, with and
# without the constants' routes, 10 cells of 1000 trials.
#   pmrobot sweep train/studies/side-by-side/online-maximin.yaml
name: side-by-side-online-maximin
worlds: [../../../worlds/paper.yaml]
configs: [../../learned-online.yaml]
seeds: 50-54
grid:
  learner.safe_backup: [maximin]
  learner.gamma_safe: [0.995]
  learner.constant_trials: [false, true]
