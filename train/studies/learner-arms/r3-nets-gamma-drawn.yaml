# Issue 42's round 3, 'r3-nets-gamma-drawn': round 2's best (one network per objective, cross-criticism
# kept, safe's discount 0.99) with the targets of the drawn minibatches only (the refit that scales,
# issue 43), 1000 trials: the control for the 2000-trial arm beside it.
# train/learned.yaml on the paper world, design seeds 100-104.
#   pmrobot sweep train/studies/learner-arms/r3-nets-gamma-drawn.yaml --out runs/arms-r3-nets-gamma-drawn
name: arms-r3-nets-gamma-drawn
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  learner.fit_shared: [false]
  learner.gamma_safe: [0.99]
  learner.fit_targets: [drawn]
