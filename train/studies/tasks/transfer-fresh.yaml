# The transfer recipe (train/transfer.yaml) trained on the tasks of the paper world and of crossing,
# seeds 40-42 (never used while designing): each run is evaluated on its own world's held-out tasks
# here, and on the other world's with `pmrobot evaluate RUN --world OTHER` (train/studies/tasks/README.md).
#   pmrobot sweep train/studies/tasks/transfer-fresh.yaml && pmrobot report runs/transfer-fresh
name: transfer-fresh
worlds: [../../../worlds/paper.yaml, ../../../worlds/crossing.yaml]
configs: [../../transfer.yaml]
seeds: 40-42
