# The learned recipe (train/learned.yaml, the fitted learner) on the paper world with seeds never used
# before in this project (30-34), with and without cross-criticism (10 cells of 1000 trials): the
# paper's claim that learning one behaviour teaches the others, where learning beats the constants.
#   pmrobot sweep train/studies/fitted-fresh/learned-ablation.yaml && pmrobot report runs/learned-ablation
name: learned-ablation
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 30-34
grid:
  learner.cross_criticism: [true, false]
