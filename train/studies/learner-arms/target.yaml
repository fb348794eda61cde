# Issue 42's arm 'target': the target net changes every 100 minibatches (5 Q-iterations of 100 per refit) against 2 of 250
# train/learned.yaml on the paper world, design seeds 100-104, one change alone.
#   pmrobot sweep train/studies/learner-arms/target.yaml --out runs/arms-target
name: arms-target
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.fit_iterations: [5]
  learner.fit_batches: [100]
