# Issue 42's arm 'nstep': three-step targets (over stored holds: 9 control steps)
# train/learned.yaml on the paper world, design seeds 100-104, one change alone.
#   pmrobot sweep train/studies/learner-arms/nstep.yaml --out runs/arms-nstep
name: arms-nstep
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.n_step: [3]
