# The vector actor-critic: train/learned.yaml's environment, controller and rewards, learnt by a policy
# per behaviour and one critic whose value heads learn every objective from every behaviour's steps
# (cross-criticism for the critic, corrected off-policy by V-trace), each policy updated as PPO
# updates (docs/learning.md). Its settings are PPO's defaults at SB3's, with the peers' minibatch.
#   pmrobot train paper --config train/actor-critic.yaml
seed: 0
trials: 4000            # behaviours in turn (E, H, S, ...), no random trials: about 550,000 env steps on paper (three PPOs at 200k: 600,000)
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
  kind: actor_critic    # a policy per behaviour and a critic with a value head per objective (pmrobot.learn.actor_critic)
  gamma: 0.99           # per step, every objective: a horizon of about 10 s (PPO's default)
  grid_size: 5          # each policy chooses among 5 x 5 torque pairs, the Q-net's grid
  cross_criticism: true # every objective's value head learns from every behaviour's steps (V-trace off-policy)
  random_trials: false  # on-policy: every trial is a behaviour's own, exploring by sampling its policy
  constant_trials: false
  safe_backup: sum
  ac_hidden: 64         # SB3's MlpPolicy: two tanh layers of 64, policy and value nets apart
  ac_layers: 2
  ac_critic: per_objective
  ac_lr: 0.0003         # PPO's defaults from here on, but the minibatch (the peers' 256)
  ac_rollout: 2048      # a behaviour learns once its finished episodes hold 2048 steps
  ac_epochs: 10
  ac_batch_size: 256
  ac_clip: 0.2
  ac_gae_lambda: 0.95
  ac_entropy: 0.0
  ac_value_coef: 0.5
  ac_max_grad_norm: 0.5
