# Design of the fitted learner, third round: inside danger a step costs the safe objective at least a
# reference step's exposure (rewards.safe_dwell_cost), so that time in danger, half of the safe
# score, is paid for (per metre of path alone, creeping through the mud is free); with the objectives
# sharing one network (as in rounds one and two) and with one network each (learner.fit_shared
# false). Design seeds 100-102 on the paper world and on gap, where round one's safe behaviour
# lingered in the pit.
#   pmrobot sweep train/studies/fitted-design/fitted-design-dwell.yaml && pmrobot report runs/fitted-design-dwell
name: fitted-design-dwell
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml]
configs: [../../learned-online.yaml]  # named learned.yaml when these cells ran: their names say "learned"
seeds: 100-102
grid:
  learner.kind: [fitted]
  rewards.safe_dwell_cost: [true]
  learner.fit_shared: [true]
