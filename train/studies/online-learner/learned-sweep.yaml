# The learned recipe (train/learned-online.yaml; its cells were named "learned" when these results were made) on seeds never used while designing it (10-14), on the world
# it was designed on (paper, seed 100) and two it was not (gap, overlap), with and without
# cross-criticism (30 cells of 1000 trials; about 55 minutes on 2 cores, measured with other work running).
#   pmrobot sweep train/studies/online-learner/learned-sweep.yaml      (-> runs/learned-sweep; run it again to finish a stopped sweep)
#   pmrobot report runs/learned-sweep           (-> runs/learned-sweep/report.md and figures)
name: learned-sweep
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml, ../../../worlds/overlap.yaml]
configs: [../../learned-online.yaml]
seeds: 10-14
grid:
  learner.cross_criticism: [true, false]
