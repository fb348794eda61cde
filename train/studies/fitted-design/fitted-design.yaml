# Design of the fitted learner (learner.kind: fitted) on the online learned recipe (train/learned-online.yaml):
# every shipped world, on the design seeds 100-102 only (27 cells of 1000 trials).
#   pmrobot sweep train/studies/fitted-design/fitted-design.yaml && pmrobot report runs/fitted-design
name: fitted-design
worlds: [../../../worlds/paper.yaml, ../../../worlds/concave.yaml, ../../../worlds/overlap.yaml, ../../../worlds/gap.yaml, ../../../worlds/large.yaml,
         ../../../worlds/narrow.yaml, ../../../worlds/trap.yaml, ../../../worlds/many.yaml, ../../../worlds/crossing.yaml]
configs: [../../learned-online.yaml]  # named learned.yaml when these cells ran: their names say "learned"
seeds: 100-102
grid:
  learner.kind: [fitted]
