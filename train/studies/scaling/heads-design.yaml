# The settings that scale, together, against train/learned.yaml as shipped (heads-design-base.yaml):
# one pass from the state to 25 x 3 values (fit_net: heads), the targets of the drawn minibatches only
# (fit_targets: drawn) and a random stream per trial (trial_streams, so that --envs 2 collects the run).
# Design seeds 100-109 on the paper and gap worlds, 1000 trials: 20 cells.
#   pmrobot sweep train/studies/scaling/heads-design.yaml --out runs/scaling-heads-design
name: scaling-heads-design
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml]
configs: [../../learned.yaml]
seeds: 100-109
grid:
  learner.fit_net: [heads]
  learner.fit_targets: [drawn]
  learner.trial_streams: [true]
