# Issue 41's side by side, our learner on the paper world alone (the first part of ours.yaml):
# train/learned.yaml as it is (1000 trials, all three behaviours together), fresh seeds 80-84: 5 cells.
#   pmrobot sweep train/studies/peers/ours-paper.yaml --out runs/peers-ours-paper
name: peers-ours-paper
worlds: [../../../worlds/paper.yaml]
configs: [../../learned.yaml]
seeds: 80-84
