# Issue 42's arm 'baseline': the recipe as shipped
# train/learned.yaml on the paper world, design seeds 100-104, one change alone.
#   pmrobot sweep train/studies/learner-arms/baseline.yaml --out runs/arms-baseline
name: arms-baseline
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
