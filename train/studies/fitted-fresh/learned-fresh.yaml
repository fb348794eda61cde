# The learned recipe (train/learned.yaml, the fitted learner) on every shipped world but the paper's,
# with seeds never used before in this project (30-34): 40 cells of 1000 trials. The paper world's
# cells are in train/studies/fitted-fresh/learned-ablation.yaml, with and without cross-criticism.
#   pmrobot sweep train/studies/fitted-fresh/learned-fresh.yaml && pmrobot report runs/learned-fresh
name: learned-fresh
worlds: [../../../worlds/concave.yaml, ../../../worlds/overlap.yaml, ../../../worlds/gap.yaml, ../../../worlds/large.yaml,
         ../../../worlds/narrow.yaml, ../../../worlds/trap.yaml, ../../../worlds/many.yaml, ../../../worlds/crossing.yaml]
configs: [../../learned.yaml]
seeds: 30-34
