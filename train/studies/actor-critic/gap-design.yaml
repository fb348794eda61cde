# Why energy stalls in danger on gap (2 of 5 report seeds time out there; PPO on the energy reward alone
# arrives in 5/5): the actor-critic as shipped beside it with cross-criticism off (each behaviour then PPO on
# its own objective), on design seeds 100-104 of the gap world (never a report seed): 10 cells.
#   pmrobot sweep train/studies/actor-critic/gap-design.yaml --out runs/ac-gap-design
name: ac-gap-design
worlds: [../../../worlds/gap.yaml]
configs: [../../actor-critic.yaml]
seeds: 100-104
trials: 4000
grid:
  learner.cross_criticism: [true, false]
