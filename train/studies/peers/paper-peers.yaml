# Issue 41's side by side, the paper world: Stable-Baselines3's PPO and DQN at their defaults
# (pmrobot.learn.peer) on each objective alone, 200,000 environment steps, on train/learned.yaml's own
# environment and torque grid, fresh seeds 80-84 (never used before): 30 cells.
#   pmrobot sweep train/studies/peers/paper-peers.yaml --out runs/peers-paper
name: peers-paper
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 80-84
grid:
  peer.algo: [ppo, dqn]
  peer.objective: [energy, hasty, safe]
