# Training that scales: does a refit that computes the targets of the transitions its minibatches
# draw (learner.fit_targets: drawn, a cost that stops growing with the store) learn what the
# whole-store refit learns? The design seeds 100-102 on the paper and gap worlds, both ways: 12 cells
# of 1000 trials of train/learned.yaml.
#   pmrobot sweep train/studies/scaling/refit-design.yaml && pmrobot report runs/scaling-refit-design
name: scaling-refit-design
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml]
configs: [../../learned.yaml]
seeds: 100-102
grid:
  learner.fit_targets: [store, drawn]
