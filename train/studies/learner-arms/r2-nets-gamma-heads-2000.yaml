# Issue 42's round 2, 'r2-nets-gamma-heads-2000': the same with heads, the targets of the drawn minibatches only (the refit that scales) and 2000 trials (about 330k env steps, against the 900k of three PPOs)
# train/learned.yaml on the paper world, design seeds 100-104.
#   pmrobot sweep train/studies/learner-arms/r2-nets-gamma-heads-2000.yaml --out runs/arms-r2-nets-gamma-heads-2000
name: arms-r2-nets-gamma-heads-2000
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
trials: 2000
grid:
  learner.fit_shared: [false]
  learner.gamma_safe: [0.99]
  learner.fit_net: [heads]
  learner.fit_targets: [drawn]
