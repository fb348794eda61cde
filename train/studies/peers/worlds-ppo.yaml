# Issue 41's side by side on the eight other shipped worlds: PPO at its defaults on each objective
# alone, 200,000 environment steps, train/learned.yaml's environment, fresh seeds 80-84: 120 cells
# (about 2.5 minutes each on one core).
#   pmrobot sweep train/studies/peers/worlds-ppo.yaml --out runs/peers-worlds
name: peers-worlds
worlds: [../../../worlds/concave.yaml, ../../../worlds/crossing.yaml, ../../../worlds/gap.yaml, ../../../worlds/large.yaml,
         ../../../worlds/many.yaml, ../../../worlds/narrow.yaml, ../../../worlds/overlap.yaml, ../../../worlds/trap.yaml]
configs: [../../learned.yaml]
seeds: 80-84
grid:
  peer.objective: [safe, energy, hasty]
  peer.algo: [ppo]
