# The learned recipe (train/learned-online.yaml; its cells were named "learned" when these results were made) with the electrical energy measure and a 30 W standby draw
# (env.standby_power: a crawl costs more per metre than a brisk pace, so the energy behaviour has a
# reason to arrive; on design seeds 100-102 of the paper world all three behaviours arrived and the
# paper's claims held in 2 of 3, against 1 of 3 without), on the fresh seeds and worlds of
# train/studies/online-learner/learned-sweep.yaml, with cross-criticism (15 cells of 1000 trials).
#   pmrobot sweep train/studies/online-learner/learned-standby.yaml && pmrobot report runs/learned-standby
name: learned-standby
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml, ../../../worlds/overlap.yaml]
configs: [../../learned-online.yaml]
seeds: 10-14
grid:
  env.energy_measure: [electrical]
  env.standby_power: [30.0]
