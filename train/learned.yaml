# The learned recipe: one controller for all three behaviours, learning carries them (the paper's
# structure, with the aligned recipe's rewards). Every behaviour drives the same navigation function
# down the `distance` field, which knows walls and obstacles only, not terrain or danger; the Q-net's
# torques reach +-0.008 (two thirds of the forward torque: enough to turn off the controller's route),
# and it sees the nearest danger (distance, angle) and the bearings of the terrain and safe fields'
# descent. The learner is the fitted one (learner.kind: fitted, docs/learning.md): every transition
# is kept and the vector Q-net refitted on all of them every 30 trials, cross-criticism joining all
# three objectives. Designed on seeds 100-102 (train/studies/fitted-design/README.md); reported on seeds 30-34, never used
# while designing. train/learned-online.yaml is the same recipe with the paper's online learner.
#   pmrobot train paper --config train/learned.yaml
seed: 0
trials: 1000            # the paper's 1000 trials, behaviours in turn, every other one random
eval_every: 30          # greedy rollouts of all behaviours every 30 trials (learning curves)
checkpoint_every: 50
env:
  dt: 0.1               # control step [s]
  substeps: 4           # pymunk steps per control step when a contact is possible
  adaptive_substeps: true  # one pymunk step when no solid is within reach
  time_limit_s: 0.0     # 0: automatic, the larger of time_limit_min_s and time_limit_factor x the
                        # geodesic time at cruising speed (terrain priced); or a fixed limit [s]
  time_limit_factor: 3.5
  time_limit_min_s: 40.0
  danger_inputs: true   # observations 15-16: distance and angle to the nearest danger region
  field_inputs: true    # observations 17-18: the bearings, relative to the heading, of the terrain
                        # and safe fields' steepest descent (where each objective's route goes next)
  field_resolution_m: 0.05  # node spacing of the cost-to-go fields
  field_margin_m: 0.1   # the fields inflate the footprint by this much against obstacles and walls
  field_terrain_at: wheels  # the terrain and safe fields price the ground under the wheels (half a
                        # track either side, worst heading), so routes keep their wheels off costly ground
  field_danger_margin_m: 0.1  # ... and charge danger's price within 0.1 m of danger too (the margin the
                        # fields keep from obstacles): the robot swings wide on bends, and a route that
                        # grazes danger pays five times the ground's price for each centimetre of error
  qnet_torque_bound: 0.008   # U_q = [-0.008, 0.008] on each wheel
controller:             # the potential field u_c (pmrobot/controller.py)
  kind: navigation      # down the gradient of a cost-to-go field (no local minima); or khatib
  field: distance       # navigation: the field of obstacles and walls only (knows no terrain)
  behaviour_fields: false  # one controller for every behaviour (the paper's structure)
  forward_torque: 0.012 # per wheel when aligned with the field: cruises at 1.13 m/s
  heading_gain: 0.01    # differential torque per rad of heading error
  yaw_damping: 0.006    # differential torque per rad/s of yaw rate
  influence_m: 1.5      # khatib only: obstacles and walls repel within this clearance
  repulsion_gain: 0.5   # khatib only: repulsion strength, relative to the unit attraction
  walls: true           # khatib only
rewards:
  recipe: aligned
  reference_speed: 0.0       # [m/s] progress unit; 0 = the controller's cruising speed (1.13)
  energy_per_metre: 0.0      # torque-seconds per metre on plain ground; 0 = the robot's 2c/(k r)
  arrival_bonus: 10.0        # added to every objective on arrival
  collision_penalty: 5.0     # subtracted from every objective per contact begun
  safe_danger_cost: 5.0      # safe: cost per step-length of path at the danger edge and inside
  safe_danger_length_m: 1.0  # ... decaying as e^(-d / 1 m) outside
  safe_length_cost: true     # safe also pays the terrain price of its path: its reward is minus the
                             # safe field's own cost per step (zero down the field at any speed)
  safe_dwell_cost: true      # inside danger a step costs safe at least a reference step's exposure:
                             # time in danger, half of the safe score, is paid for (per metre alone,
                             # creeping through the mud is free). Chosen on design seeds 100-102
  progress: field            # progress = decrease of each objective's cost-to-go field (energy and
                             # hasty: 1/torque_scale per metre; safe: plus the danger exposure), on
                             # the routes the footprint can take; or terrain, straight (straight line)
  safe_lookahead: true       # terrain and straight only: safe's potential adds the exposure ahead
learner:
  gamma: 0.9            # per step (energy and safe): a horizon of about 1 s, longer than the
                        # speed's 0.67 s time constant, so that less torque is seen to mean less progress
  gamma_energy: 0.97    # energy's own discount: a horizon of about 3 s (0.9 learned to crawl through mud)
  gamma_hasty: 0.8      # hasty's own discount (0: gamma). Chosen on tuning seeds 100-102, not 0-4
  lr: 0.001             # SGD step on 0.5 TD^2
  lr_final_factor: 0.1  # the step falls linearly to 0.1 x lr by the last trial (the greedy
                        # behaviours settle instead of flipping between late snapshots)
  grid_size: 5          # the max over U_q searches 5 x 5 candidate torque pairs
  hidden: 50            # paper: 50 sigmoid units per objective
  init_scale: 0.5
  sigma_max_factor: 2.0 # sigma_max = 2 x the torque bound (Step 8's sigma is unitless)
  cross_criticism: true
  kind: fitted          # batch fitted vector Q-iteration; online: the paper's learner (the keys above)
  fit_every: 30         # refit the net on the whole store after every 30 trials
  fit_iterations: 2     # Q-iterations per refit, each against the net as it was (the target changes only here)
  fit_batches: 250      # Adam minibatches per iteration ...
  fit_batch_size: 256   # ... of 256 transitions drawn from the store
  fit_lr: 0.001
  fit_lr_final_factor: 1.0
  fit_loss: mse
  fit_hidden: 64        # two tanh layers of 64 units over (state, action), one output per objective
  fit_layers: 2
  fit_shared: true      # the objectives share the hidden layers (false: one network each)
  fit_normalise_targets: true  # each objective fitted to its targets standardised
  action_hold: 3        # a chosen torque pair is held for 3 control steps (one stored transition)
  epsilon_start: 0.2    # epsilon-greedy over the grid in the behaviours' own trials, 0.2 falling to 0.02
  epsilon_end: 0.02
  store_capacity: 500000  # transitions kept per seed
  safe_backup: sum      # the safe objective's backup: the return of its rewards. maximin (the safety Bellman
                        # equation, with gamma_safe 0.995) won on design seeds 100-109 and did not replicate on
                        # fresh seeds 50-54 (train/studies/safe-backup, train/studies/side-by-side)
