# The paper's recipe: rewards of eqs. (5)-(8) as read (docs/learning.md), with only the deviations
# without which the three behaviours do not exist at all (docs/deviations.md):
#  - energy_term exp100: the printed 4/(1+100 e^(|u_r|+|u_l|)) varies by 0.0016 over the whole
#    torque range, no signal; 4/(1+e^(100(|u_r|+|u_l|))) is read as what was meant.
#  - obstacle_amplitude 10 (paper: 100): 100 swamps every other term.
#  - qnet_torque_bound 0.004, a third of the controller's 0.012 forward torque: the paper's
#    positive per-step rewards make arriving a loss, and a larger bound lets the energy and safe
#    behaviours stall rather than arrive.
seed: 0
trials: 1000            # the paper's 1000 trials, behaviours in turn, every other one random
eval_every: 30          # greedy rollouts of all behaviours every 30 trials (learning curves)
checkpoint_every: 50
env:
  dt: 0.1               # control step [s]
  substeps: 4           # pymunk steps per control step when a contact is possible
  adaptive_substeps: true  # one pymunk step when no solid is within reach
  time_limit_s: 0.0     # 0: automatic, the larger of time_limit_min_s and time_limit_factor x the
                        # geodesic time at cruising speed (40 s on worlds/paper.yaml); or fixed [s]
  time_limit_factor: 3.5
  time_limit_min_s: 40.0
  qnet_torque_bound: 0.004   # U_q = [-0.004, 0.004] on each wheel
controller:             # the potential field u_c (pmrobot/controller.py)
  kind: khatib          # the classic attraction-repulsion field (local minima); or navigation
  forward_torque: 0.012 # per wheel when aligned with the field: cruises at 1.13 m/s
  heading_gain: 0.01    # differential torque per rad of heading error
  yaw_damping: 0.006    # differential torque per rad/s of yaw rate
  influence_m: 1.5      # obstacles and walls repel within this clearance
  repulsion_gain: 0.5   # Khatib repulsion strength, relative to the unit attraction
  walls: true
rewards:
  recipe: paper
  energy_term: exp100   # 'printed' for the literal eq. (6)
  torque_limit: 0.04    # P applies above this torque on either wheel (eq. 6)
  overpower_penalty: -10.0
  obstacle_amplitude: 10.0   # paper: 100
  obstacle_decay: 5.0   # [1/m], the paper's e^(-5 |d - 0.5|) with d the clearance
  obstacle_close_m: 0.5 # r_obs penalises within this clearance, else +1
  obstacle_far_reward: 1.0
  danger_amplitude: 100.0    # eq. (8)
  danger_decay: 5.0     # [1/m]
  hasty_gain: 4.0       # eq. (7)
learner:
  gamma: 0.7            # per step; >= 0.9 stalled and flip-flopped in the feasibility study
  lr: 0.001             # SGD step on 0.5 TD^2
  grid_size: 5          # the max over U_q searches 5 x 5 candidate torque pairs
  hidden: 50            # paper: 50 sigmoid units per objective
  init_scale: 0.5
  sigma_max_factor: 2.0 # sigma_max = 2 x the torque bound (Step 8's sigma is unitless)
  cross_criticism: true
