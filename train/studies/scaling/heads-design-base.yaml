# train/learned.yaml as shipped (fit_net: pair_input, fit_targets: store), the baseline of
# heads-design.yaml: design seeds 100-109 on the paper and gap worlds, 1000 trials: 20 cells.
#   pmrobot sweep train/studies/scaling/heads-design-base.yaml --out runs/scaling-heads-design-base
name: scaling-heads-design-base
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml]
configs: [../../learned.yaml]
seeds: 100-109
