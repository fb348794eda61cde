# Training that scales, on seeds never used in design (50-54): the drawn and the pool refit on the
# paper and gap worlds, beside the whole-store refit's runs of the same seeds and worlds
# (train/studies/safe-backup/fresh-sum.yaml, train/learned.yaml as landed). 20 cells of 1000 trials.
#   pmrobot sweep train/studies/scaling/refit-fresh.yaml
#   python train/studies/fitted-fresh/bar_table.py runs/safe-backup-fresh-sum runs/scaling-refit-fresh
name: scaling-refit-fresh
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml]
configs: [../../learned.yaml]
seeds: 50-54
grid:
  learner.fit_targets: [drawn, pool]
