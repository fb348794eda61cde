# Every shipped world x both recipes x 5 seeds (90 cells of 1000 trials): does one recipe file serve
# every map? The tables per world and claim are in train/studies/worlds/README.md.
#   pmrobot sweep train/studies/worlds/worlds.yaml            (-> runs/worlds; run it again to finish a stopped sweep)
#   pmrobot report runs/worlds                 (-> runs/worlds/report.md and figures)
# Designed on: paper, concave, overlap, gap, large, narrow. Held back while designing (reported
# separately): trap, many, crossing.
name: worlds
worlds: [../../../worlds/paper.yaml, ../../../worlds/concave.yaml, ../../../worlds/overlap.yaml, ../../../worlds/gap.yaml, ../../../worlds/large.yaml,
         ../../../worlds/narrow.yaml, ../../../worlds/trap.yaml, ../../../worlds/many.yaml, ../../../worlds/crossing.yaml]
configs: [../../aligned.yaml, ../../paper.yaml]
seeds: 0-4
