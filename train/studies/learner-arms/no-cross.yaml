# Issue 42's arm 'no-cross': cross-criticism off: each objective learns from its own behaviour's steps only
# train/learned.yaml on the paper world, design seeds 100-104, one change alone.
#   pmrobot sweep train/studies/learner-arms/no-cross.yaml --out runs/arms-no-cross
name: arms-no-cross
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.cross_criticism: [false]
