# Design round 7 of the fitted learner (train/studies/fitted-design/README.md, "Design"): temporally extended random trials.
# The paper's random trials draw a fresh torque pair at every choice; it averages out, so the store never
# holds a route of a sustained offset, such as the best constant's. With learner.random_segment N a random
# trial keeps a grid pair for a geometric number of choices of mean N (10: 3 s; 40: about a whole episode).
# Design seeds 100-102 only; the round-3 arms are the baseline (the same recipe with segments 0).
#   pmrobot sweep train/studies/fitted-design/fitted-design-segments.yaml && pmrobot report runs/fitted-design-segments
name: fitted-design-segments
worlds: [../../../worlds/paper.yaml, ../../../worlds/gap.yaml]
configs: [../../learned.yaml]
seeds: 100-102
grid:
  learner.random_segment: [10.0, 40.0]
