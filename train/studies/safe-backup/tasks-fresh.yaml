# Issue 35's held-out tasks: train/learned.yaml across the paper world's tasks, then 20 held-out pairs a
# seed, each against its own best constant. Seeds 55-59, never used before.
#   pmrobot sweep train/studies/safe-backup/tasks-fresh.yaml && pmrobot report runs/safe-backup-tasks-fresh
#   python train/studies/tasks/margins.py runs/safe-backup-tasks-fresh/cells/*/evaluation.json > train/results/safe-backup/tasks-fresh.md
name: safe-backup-tasks-fresh
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 55-59
grid:
  env.tasks: [true]
