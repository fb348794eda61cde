# Issue 41's side by side, our learner: train/learned.yaml as it is (1000 trials, all three behaviours
# together) on all nine shipped worlds, fresh seeds 80-84: 45 cells.
#   pmrobot sweep train/studies/peers/ours.yaml --out runs/peers-ours
name: peers-ours
worlds: [../../../worlds/paper.yaml, ../../../worlds/concave.yaml, ../../../worlds/crossing.yaml, ../../../worlds/gap.yaml,
         ../../../worlds/large.yaml, ../../../worlds/many.yaml, ../../../worlds/narrow.yaml, ../../../worlds/overlap.yaml,
         ../../../worlds/trap.yaml]
configs: [../../learned.yaml]
seeds: 80-84
