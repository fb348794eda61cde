# Judged on maps never seen (issue 35): train/learned.yaml on five generated maps that are not in the
# repository before this study (pmrobot generate-worlds --count 5 --seed 3000, kept in maps/), seeds 20-21,
# 10 cells of 1000 trials; each cell then evaluated against its map's optimum (README.md).
#   pmrobot sweep train/studies/unseen-maps/unseen.yaml
name: unseen-maps
worlds: [maps/gen-3000-0000.yaml, maps/gen-3000-0001.yaml, maps/gen-3000-0002.yaml, maps/gen-3000-0003.yaml, maps/gen-3000-0004.yaml]
configs: [../../learned.yaml]
seeds: 20-21
