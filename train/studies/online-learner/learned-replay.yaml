# The learned recipe with experience replay (learner.replay: 32; on design seeds 100-102 of the paper
# world it kept safe out of the mud in 3 of 3, against 1 of 3 without), on the fresh seeds and worlds
# of train/studies/online-learner/learned-sweep.yaml, with cross-criticism (15 cells of 1000 trials; about 40 minutes on
# 2 cores: replay makes a trial about four times as long).
#   pmrobot sweep train/studies/online-learner/learned-replay.yaml && pmrobot report runs/learned-replay
name: learned-replay
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml, ../../../worlds/overlap.yaml]
configs: [../../learned-online.yaml]
seeds: 10-14
grid:
  learner.replay: [32]
