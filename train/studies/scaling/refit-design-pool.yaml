# Training that scales, the refit's third form: each iteration draws a pool of fit_target_pool
# transitions, computes their targets, and its minibatches draw from the pool (learner.fit_targets:
# pool, a cost bounded by the pool). The same design seeds and worlds as refit-design.yaml, two pool
# sizes: 12 cells of 1000 trials of train/learned.yaml.
#   pmrobot sweep train/studies/scaling/refit-design-pool.yaml && pmrobot report runs/scaling-refit-design-pool
name: scaling-refit-design-pool
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml]
configs: [../../learned.yaml]
seeds: 100-102
grid:
  learner.fit_targets: [pool]
  learner.fit_target_pool: [16384, 32768]
