# Routes that must cross danger (issue 35, item 3), design on seeds 100-109 of the `many` world, where
# the best constant's safe route passes through danger (0.00 m, 4.6 s in it): the maximin backup at
# gamma_safe 0.995 with the margin 0 inside danger (as landed) or minus the depth inside it (a signed
# distance, learner.safe_inside_depth 1). The landed sum on this world: fresh-nine.yaml (seeds 50-54).
#   pmrobot sweep train/studies/safe-backup/design-depth.yaml
name: safe-backup-depth
worlds: [../../../worlds/many.yaml]
configs: [../../learned.yaml]
seeds: 100-109
grid:
  learner.safe_backup: [maximin]
  learner.gamma_safe: [0.995]
  learner.safe_inside_depth: [0, 1]
