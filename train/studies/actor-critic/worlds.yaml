# The actor-critic on the eight other shipped worlds, seeds 80-84: the seeds of issue 41's side by side,
# so that each world's table stands beside the PPO there on the same seeds (never used for the actor-critic).
#   pmrobot sweep train/studies/actor-critic/worlds.yaml --out runs/ac-worlds
name: ac-worlds
worlds: [../../../worlds/concave.yaml, ../../../worlds/crossing.yaml, ../../../worlds/gap.yaml, ../../../worlds/many.yaml,
         ../../../worlds/overlap.yaml, ../../../worlds/trap.yaml, ../../../worlds/narrow.yaml, ../../../worlds/large.yaml]
configs: [../../actor-critic.yaml]
seeds: 80-84
trials: 4000
