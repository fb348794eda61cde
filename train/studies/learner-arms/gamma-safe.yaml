# Issue 42's arm 'gamma-safe': the peers' discount for safe, 0.99 per control step (a horizon of 10 s) against 0.9
# train/learned.yaml on the paper world, design seeds 100-104, one change alone.
#   pmrobot sweep train/studies/learner-arms/gamma-safe.yaml --out runs/arms-gamma-safe
name: arms-gamma-safe
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.gamma_safe: [0.99]
