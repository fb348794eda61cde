# Design of the fitted learner, fifth round (after the fresh-seed sweeps, for the next design step):
# Huber loss (learner.fit_loss huber) on train/learned.yaml; design seeds 100-102 on the paper world.
#   pmrobot sweep train/studies/fitted-design/fitted-design-huber.yaml && pmrobot report runs/fitted-design-huber
name: fitted-design-huber
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-102
grid:
  learner.fit_loss: [huber]
