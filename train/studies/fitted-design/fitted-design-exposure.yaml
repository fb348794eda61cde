# Design round 6 of the fitted learner (train/studies/fitted-design/README.md, "Design"): the safe objective's price of
# exposure. The safe reward and field pay 5 e^(-d / 1 m) per metre near danger (rewards.safe_danger_cost),
# which balances a metre of detour at about 1.6 m from danger: what the best constant pair already keeps
# on the paper world. Does a higher price (20: the balance at 3 m) let the safe behaviour keep farther
# than a constant can? Design seeds 100-102 only; the round-3 arms are the baseline (the same recipe at 5).
#   pmrobot sweep train/studies/fitted-design/fitted-design-exposure.yaml && pmrobot report runs/fitted-design-exposure
name: fitted-design-exposure
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml]
configs: [../../learned.yaml]
seeds: 100-102
grid:
  rewards.safe_danger_cost: [20.0]
