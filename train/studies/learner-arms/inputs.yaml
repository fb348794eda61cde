# Issue 42's arm 'inputs': train/general.yaml's map-independent inputs (no position; 8 range beams to 5 m; distances to 10 m)
# train/learned.yaml on the paper world, design seeds 100-104, one change alone.
#   pmrobot sweep train/studies/learner-arms/inputs.yaml --out runs/arms-inputs
name: arms-inputs
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 100-104
grid:
  env.position_inputs: [false]
  env.input_distance_m: [10.0]
  env.range_beams: [8]
  env.range_m: [5.0]
