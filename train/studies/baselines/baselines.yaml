# What learning adds over the best constant torque pair (train/studies/baselines/README.md): both recipes on the paper
# world, on seeds never used while designing either. pmrobot sweep train/studies/baselines/baselines.yaml && pmrobot report runs/baselines
name: baselines
worlds: [../../../worlds/paper.yaml]
configs: [../../aligned.yaml, ../../paper.yaml]
seeds: 10-14
