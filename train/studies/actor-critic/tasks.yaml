# The actor-critic across the paper world's tasks (a training (start, target) drawn every trial), then
# evaluated on 20 held-out pairs, each against its own best constant. Fresh seeds 75-79.
#   pmrobot sweep train/studies/actor-critic/tasks.yaml --out runs/ac-tasks
name: ac-tasks
worlds: [../../../worlds/paper.yaml]
configs: [../../actor-critic.yaml]
seeds: 75-79
trials: 4000
grid:
  env.tasks: [true]
