# Design of the fitted learner, second round: the safe score as the safe reward
# (rewards.safe_approach_cost with env.nearest_input) and the safe objective discounted as energy is
# (0.97), on the design seeds 100-102 of three worlds where the first round's safe behaviour fell short.
#   pmrobot sweep train/studies/fitted-design/fitted-design-safe.yaml && pmrobot report runs/fitted-design-safe
name: fitted-design-safe
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml, ../../../worlds/concave.yaml]
configs: [../../learned-online.yaml]  # named learned.yaml when these cells ran: their names say "learned"
seeds: 100-102
grid:
  learner.kind: [fitted]
  env.nearest_input: [true]
  rewards.safe_approach_cost: [30.0]
  learner.gamma_safe: [0.97]
