# Fresh seeds 50-54 (never used before in this project) with the setting the design seeds chose: the
# maximin backup at gamma_safe 0.995, no constant trials; on the paper world (the spread), on gap, and on
# crossing, where every route crosses danger (there every margin is 0 inside danger: does it still rank
# the routes?). The landed recipe on the same cells: fresh-sum.yaml.
#   pmrobot sweep train/studies/safe-backup/fresh-maximin.yaml && pmrobot report runs/safe-backup-fresh-maximin
name: safe-backup-fresh-maximin
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml, ../../../worlds/crossing.yaml]
configs: [../../learned.yaml]
seeds: 50-54
grid:
  learner.safe_backup: [maximin]
  learner.gamma_safe: [0.995]
