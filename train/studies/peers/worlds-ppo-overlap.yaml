# worlds-ppo-safe.yaml's overlap cells alone: PPO on the safe reward alone on overlap, seeds 80-84.
#   pmrobot sweep train/studies/peers/worlds-ppo-overlap.yaml --out runs/peers-worlds-worlds-ppo-overlap
name: peers-worlds
worlds: [../../../worlds/overlap.yaml]
configs: [../../learned.yaml]
seeds: 80-84
grid:
  peer.objective: [safe]
  peer.algo: [ppo]
