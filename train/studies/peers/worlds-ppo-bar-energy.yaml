# worlds-ppo-bar.yaml's second part: PPO on the energy reward alone on gap, seeds 80-84.
#   pmrobot sweep train/studies/peers/worlds-ppo-bar-energy.yaml --out runs/peers-worlds-worlds-ppo-bar-energy
name: peers-worlds
worlds: [../../../worlds/gap.yaml]
configs: [../../learned.yaml]
seeds: 80-84
grid:
  peer.objective: [energy]
  peer.algo: [ppo]
