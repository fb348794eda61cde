# Issue 42's arm 'heads': a head per torque pair (DQN's form) against the (state, action) input
# train/learned.yaml on the paper world, design seeds 100-104, one change alone.
#   pmrobot sweep train/studies/learner-arms/heads.yaml --out runs/arms-heads
name: arms-heads
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.fit_net: [heads]
