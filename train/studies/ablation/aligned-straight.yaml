# The aligned recipe as it was before the cost-to-go fields (kept to reproduce the cross-criticism
# ablation in train/studies/ablation/README.md, and as the baseline the fields are measured against): progress along
# the straight line to the target with terrain surcharges, safe's look-ahead of the danger on that
# line, the Khatib potential field, a fixed 40 s time limit. Unchanged otherwise from aligned.yaml.
seed: 0
trials: 1000
eval_every: 30
checkpoint_every: 50
env:
  dt: 0.1
  substeps: 4
  adaptive_substeps: true
  time_limit_s: 40.0    # fixed
  qnet_torque_bound: 0.004
controller:
  kind: khatib
  forward_torque: 0.012
  heading_gain: 0.01
  yaw_damping: 0.006
  influence_m: 1.5
  repulsion_gain: 0.5
  walls: true
rewards:
  recipe: aligned
  reference_speed: 0.0
  energy_per_metre: 0.0
  arrival_bonus: 10.0
  collision_penalty: 5.0
  safe_danger_cost: 5.0
  safe_danger_length_m: 1.0
  safe_lookahead: true
  progress: terrain     # the straight-line distance with terrain surcharges
learner:
  gamma: 0.9
  gamma_hasty: 0.8
  lr: 0.001
  grid_size: 5
  hidden: 50
  init_scale: 0.5
  sigma_max_factor: 2.0
  cross_criticism: true
