# Fresh seeds 50-54 (never used before in this project) on the six shipped worlds that fresh-sum.yaml
# leaves out: with it, train/learned.yaml on all nine shipped worlds, the issue's first report.
#   pmrobot sweep train/studies/safe-backup/fresh-nine.yaml
#   python train/studies/fitted-fresh/bar_table.py runs/safe-backup-fresh-sum runs/safe-backup-fresh-nine
name: safe-backup-fresh-nine
worlds: [../../../worlds/concave.yaml, ../../../worlds/large.yaml, ../../../worlds/many.yaml, ../../../worlds/narrow.yaml, ../../../worlds/overlap.yaml, ../../../worlds/trap.yaml]
configs: [../../learned.yaml]
seeds: 50-54
