# The yardstick of issue 42's report: Stable-Baselines3's PPO at its defaults on each objective alone,
# 300,000 environment steps, on train/learned.yaml's environment (train/actor-critic.yaml's, to the
# letter), seeds 70-74: 15 cells.
#   pmrobot sweep train/studies/actor-critic/ppo-300k.yaml --out runs/ac-ppo-300k
name: ac-ppo-300k
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 70-74
grid:
  peer.algo: [ppo]
  peer.objective: [energy, hasty, safe]
  peer.steps: [300000]
