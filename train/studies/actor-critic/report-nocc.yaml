# Cross-criticism's effect on the actor-critic: report.yaml with every value head learning from its
# own behaviour's steps only (each behaviour is then PPO on its own objective), seeds 70-74.
#   pmrobot sweep train/studies/actor-critic/report-nocc.yaml --out runs/ac-report-nocc
name: ac-report-nocc
worlds: [../../../worlds/paper.yaml]
configs: [../../actor-critic.yaml]
seeds: 70-74
trials: 4000
grid:
  learner.cross_criticism: [false]
