# Hasty on plain ground, the energy behaviour on slippery ground and in danger (where a wheel's torque
# is scaled down): an example of a rule on the terrain under the wheels.
#   pmrobot evaluate RUN_DIR --selector train/selectors/hasty-on-ice-energy.yaml
min_dwell_s: 0.5
rules:
  - {when: "terrain_scale < 1", use: energy}
  - {use: hasty}
