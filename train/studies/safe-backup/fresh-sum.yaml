# Fresh seeds 50-54 (never used before in this project), the landed recipe (the sum backup): the safe
# margin's spread on the paper world, and the same worlds as fresh-maximin.yaml, for the side by side.
#   pmrobot sweep train/studies/safe-backup/fresh-sum.yaml && pmrobot report runs/safe-backup-fresh-sum
name: safe-backup-fresh-sum
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml, ../../../worlds/crossing.yaml]
configs: [../../learned.yaml]
seeds: 50-54
