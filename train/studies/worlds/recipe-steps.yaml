# What this round's three changes to train/aligned.yaml bought, on every shipped world x seeds 0-4:
# the recipe before them (one controller for every behaviour, safe paying exposure only, terrain read
# at the centre, no danger margin) and with only a controller per behaviour; the next step is
# train/studies/worlds/danger-margin.yaml, and the shipped recipe's own cells are the worlds sweep's
# (train/studies/worlds/worlds.yaml). 90 cells; about 50 minutes on 2 cores.
#   pmrobot sweep train/studies/worlds/recipe-steps.yaml && pmrobot report runs/recipe-steps   (tables in train/studies/worlds/README.md)
name: recipe-steps
worlds: [../../../worlds/paper.yaml, ../../../worlds/concave.yaml, ../../../worlds/overlap.yaml, ../../../worlds/gap.yaml, ../../../worlds/large.yaml,
         ../../../worlds/narrow.yaml, ../../../worlds/trap.yaml, ../../../worlds/many.yaml, ../../../worlds/crossing.yaml]
configs: [../../aligned.yaml]
seeds: 0-4
grid:
  controller.behaviour_fields: [false, true]
  rewards.safe_length_cost: [false]
  env.field_terrain_at: [centre]
  env.field_danger_margin_m: [0.0]
