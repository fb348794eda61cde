# The cross-criticism ablation (train/studies/ablation/README.md): the paper recipe and the aligned recipe as it was
# before the cost-to-go fields (aligned-straight.yaml), with and
# without cross-criticism, 10 seeds each (40 cells of 1000 trials; about 25 minutes on 2 cores).
#   pmrobot sweep train/studies/ablation/ablation.yaml            (-> runs/ablation; run it again to finish a stopped sweep)
#   pmrobot report runs/ablation                 (-> runs/ablation/report.md and figures)
name: ablation
worlds: [../../../worlds/paper.yaml]
configs: [../../paper.yaml, aligned-straight.yaml]
seeds: 0-9
grid:
  learner.cross_criticism: [true, false]
