# Design of the fitted learner, fourth round (after the fresh-seed sweeps, for the next design step):
# a step size that falls over the run to a tenth (learner.fit_lr_final_factor 0.1), so that the last
# snapshot settles, on train/learned.yaml; design seeds 100-102 on the paper world.
#   pmrobot sweep train/studies/fitted-design/fitted-design-settle.yaml && pmrobot report runs/fitted-design-settle
name: fitted-design-settle
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-102
grid:
  learner.fit_lr_final_factor: [0.1]
