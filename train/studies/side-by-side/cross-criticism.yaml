# Cross-criticism on and off for the recipe issue 35 keeps (train/learned.yaml, the sum backup), paper
# world, fresh seeds 50-54: the paper's claim that learning one behaviour teaches the others, read as
# trials to threshold (pmrobot compare) and the last snapshots' margins. The 5 "off" cells of 1000
# trials; the "on" runs are fitted.yaml's cells with the sum backup and no constant trials.
#   pmrobot sweep train/studies/side-by-side/cross-criticism.yaml
name: side-by-side-cross-criticism
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 50-54
grid:
  learner.cross_criticism: [false]
