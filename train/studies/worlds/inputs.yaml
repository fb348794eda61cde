# What the aligned recipe's two learner additions bought: the field bearings as Q-net inputs and the
# falling step size, crossed, on worlds/paper.yaml over seeds 0-4 (20 cells; about 20 minutes on 2 cores).
#   pmrobot sweep train/studies/worlds/inputs.yaml && pmrobot report runs/inputs    (tables in train/studies/worlds/README.md)
name: inputs
worlds: [../../../worlds/paper.yaml]
configs: [../../aligned.yaml]
seeds: 0-4
grid:
  env.field_inputs: [true, false]
  learner.lr_final_factor: [0.1, 1.0]
