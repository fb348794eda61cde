# The learned recipe with the paper's online learner (train/learned-online.yaml) on the fitted learner's
# fresh seeds 30-34, on the three worlds of the online learner's earlier sweeps: both learners side by
# side on the same worlds and seeds (15 cells of 1000 trials). The dwell cost is the fitted recipe's.
#   pmrobot sweep train/studies/online-learner/learned-online-fresh.yaml && pmrobot report runs/learned-online-fresh
name: learned-online-fresh
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml, ../../../worlds/overlap.yaml]
configs: [../../learned-online.yaml]
seeds: 30-34
grid:
  rewards.safe_dwell_cost: [true]
