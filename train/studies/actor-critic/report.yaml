# Issue 42's report, the paper world: the vector actor-critic (train/actor-critic.yaml) at 4,000 trials,
# fresh seeds 70-74 (never used before). Stands beside ppo-300k.yaml's PPOs on the same seeds.
#   pmrobot sweep train/studies/actor-critic/report.yaml --out runs/ac-report
name: ac-report
worlds: [../../../worlds/paper.yaml]
configs: [../../actor-critic.yaml]
seeds: 70-74
trials: 4000
