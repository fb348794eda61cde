# The landed recipe (train/learned.yaml, the sum backup) on the cells of design-depth.yaml: the `many`
# world, design seeds 100-109, 10 cells of 1000 trials.
#   pmrobot sweep train/studies/safe-backup/design-depth-sum.yaml
name: safe-backup-depth-sum
worlds: [../../../worlds/many.yaml]
configs: [../../learned.yaml]
seeds: 100-109
