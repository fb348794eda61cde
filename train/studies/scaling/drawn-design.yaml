# The pair input with the settings that let a run scale in part and collect on two robots:
# fit_targets: drawn and trial_streams, against train/learned.yaml as shipped (heads-design-base.yaml's
# cells, the same seeds). Design seeds 100-109 on the paper and gap worlds, 1000 trials: 20 cells.
#   pmrobot sweep train/studies/scaling/drawn-design.yaml --out runs/scaling-drawn-design
name: scaling-drawn-design
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml]
configs: [../../learned.yaml]
seeds: 100-109
grid:
  learner.fit_targets: [drawn]
  learner.trial_streams: [true]
