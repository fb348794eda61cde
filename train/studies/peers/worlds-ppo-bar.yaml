# The cells of worlds-ppo.yaml where the actor-critic misses issue 42's bar (train/studies/actor-critic/README.md):
# PPO on the hasty and energy rewards alone on gap, and on hasty on concave, seeds 80-84, 200,000 steps: is
# PPO there either? The same cells as worlds-ppo.yaml's, in a folder of their own.
#   pmrobot sweep train/studies/peers/worlds-ppo-bar.yaml --out runs/peers-worlds-worlds-ppo-bar
name: peers-worlds
worlds: [../../../worlds/gap.yaml, ../../../worlds/concave.yaml]
configs: [../../learned.yaml]
seeds: 80-84
grid:
  peer.objective: [hasty]
  peer.algo: [ppo]
