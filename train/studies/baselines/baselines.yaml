# What learning adds over the best constant torque pair (docs/results.md): both recipes on the paper
# world, on seeds never used while designing either. pmrobot sweep train/baselines.yaml && pmrobot report runs/baselines
name: baselines
worlds: [../worlds/paper.yaml]
configs: [aligned.yaml, paper.yaml]
seeds: 10-14
