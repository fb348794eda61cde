# Judged on maps never seen (issue 35): train/learned.yaml on five generated maps that are not in the
# repository (pmrobot generate-worlds --count 5 --seed 3000 -o runs/unseen-3000/maps), seeds 20-21,
# 10 cells of 1000 trials; each cell then evaluated against its map's optimum (README.md).
#   pmrobot sweep train/studies/unseen-maps/unseen.yaml
name: unseen-maps
worlds: [../../../runs/unseen-3000/maps/gen-3000-0000.yaml, ../../../runs/unseen-3000/maps/gen-3000-0001.yaml, ../../../runs/unseen-3000/maps/gen-3000-0002.yaml, ../../../runs/unseen-3000/maps/gen-3000-0003.yaml, ../../../runs/unseen-3000/maps/gen-3000-0004.yaml]
configs: [../../learned.yaml]
seeds: 20-21
