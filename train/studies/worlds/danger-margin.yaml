# What the danger margin bought (env.field_danger_margin_m: 0.1 in train/aligned.yaml): the aligned
# recipe without it, on every shipped world x seeds 0-4 (45 cells; about 40 minutes on 2 cores). The
# recipe with it is the worlds sweep's aligned half (train/studies/worlds/worlds.yaml).
#   pmrobot sweep train/studies/worlds/danger-margin.yaml && pmrobot report runs/danger-margin   (tables in train/studies/worlds/README.md)
name: danger-margin
worlds: [../../../worlds/paper.yaml, ../../../worlds/concave.yaml, ../../../worlds/overlap.yaml, ../../../worlds/gap.yaml, ../../../worlds/large.yaml,
         ../../../worlds/narrow.yaml, ../../../worlds/trap.yaml, ../../../worlds/many.yaml, ../../../worlds/crossing.yaml]
configs: [../../aligned.yaml]
seeds: 0-4
grid:
  env.field_danger_margin_m: [0.0]
