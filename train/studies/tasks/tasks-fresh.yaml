# The learned recipe (train/learned.yaml, the fitted learner) across the paper world's tasks: a training
# task (start, target) drawn every trial from the tasks section of worlds/paper.yaml, then evaluated on
# 20 held-out pairs, each against its own best constant. Seeds 40-44, never used while designing.
#   pmrobot sweep train/studies/tasks/tasks-fresh.yaml && pmrobot report runs/tasks-fresh
name: tasks-fresh
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 40-44
grid:
  env.tasks: [true]
