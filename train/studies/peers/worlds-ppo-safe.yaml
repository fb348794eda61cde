# Issue 41's side by side on the eight other shipped worlds, the safe third of worlds-ppo.yaml first
# (safe is where PPO and ours part): PPO at its defaults on the safe reward alone, 200,000 environment
# steps, train/learned.yaml's environment, fresh seeds 80-84: 40 cells. Its cells are worlds-ppo.yaml's
# own, so running that file into the same folder afterwards adds only energy and hasty.
#   pmrobot sweep train/studies/peers/worlds-ppo-safe.yaml --out runs/peers-worlds
name: peers-worlds
worlds: [../../../worlds/concave.yaml, ../../../worlds/crossing.yaml, ../../../worlds/gap.yaml, ../../../worlds/large.yaml,
         ../../../worlds/many.yaml, ../../../worlds/narrow.yaml, ../../../worlds/overlap.yaml, ../../../worlds/trap.yaml]
configs: [../../learned.yaml]
seeds: 80-84
grid:
  peer.objective: [safe]
  peer.algo: [ppo]
