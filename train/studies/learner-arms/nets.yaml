# Issue 42's arm 'nets': one network per objective (the paper's form) against the shared trunk
# train/learned.yaml on the paper world, design seeds 100-104, one change alone.
#   pmrobot sweep train/studies/learner-arms/nets.yaml --out runs/arms-nets
name: arms-nets
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.fit_shared: [false]
