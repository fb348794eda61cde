# The learned recipe with the paper's online learner (learner.kind: online, the default), as it was
# designed and reported before the fitted learner: train/learned.yaml is the same recipe with it.
# One controller, learning carries the behaviours (the paper's structure, with the aligned recipe's
# rewards): every behaviour drives the same navigation function down the `distance` field, which knows
# walls and obstacles only, not terrain or danger; cross-criticism joins all three objectives; the
# Q-net's torques reach +-0.008 (two thirds of the forward torque: enough to turn off the controller's
# route), and it sees the nearest danger (distance, angle) and the bearings of the terrain and safe
# fields' descent. Energy is discounted less (0.97: the arrival is in view), so that it does not
# learn to crawl. Designed on worlds/paper.yaml with seed 100 (train/studies/online-learner/README.md, "Learning that
# carries the behaviours"); reported on seeds 10-14 and on worlds it was not designed on.
#   pmrobot train paper --config train/learned-online.yaml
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
  safe_backup: sum      # the safe objective's backup, as train/learned.yaml's. With maximin (gamma_safe 0.995) all
                        # three arrive in 3 of fresh seeds 50-54 instead of 0, and safe still keeps 1.4 m nearer
                        # danger than its constant (train/studies/side-by-side)
