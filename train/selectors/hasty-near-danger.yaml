# Hasty, but safe near danger: the hasty behaviour drives, and the safe one takes over while the
# robot is within 1 m of a danger region. The threshold was set on worlds/paper.yaml seed 0 only
# (where the safe behaviour passes the mud 0.27 m away and hasty 0.09 m); seeds 1-4 and other worlds
# were held back (train/studies/selectors/README.md).
#   pmrobot evaluate RUN_DIR --selector train/selectors/hasty-near-danger.yaml
min_dwell_s: 0.5          # a behaviour drives at least 0.5 s before another takes over
rules:
  - {when: "danger_distance < 1.0", use: safe}
  - {use: hasty}
