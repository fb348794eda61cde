# The paper's working environment (Fig. 2): one obstacle, two slippery regions, one danger region.
# The figure itself was lost in extraction. Here the straight line from start to target grazes
# the rock and runs through the mud; each slippery region lies on one of the two ways round it.
name: paper
description: One obstacle, two slippery regions, one danger region (paper Fig. 2).
bounds: [[0, 0], [10, 10]]
start:  {position: [1, 1], heading_deg: 45}
target: {position: [9, 9], radius: 0.3}
regions:
  - name: rock
    kind: obstacle
    polygon: [[3.5, 2.2], [5.0, 2.2], [5.0, 3.7], [3.5, 3.7]]
  - name: ice-north
    kind: slippery
    circle: {center: [5.0, 8.2], radius: 0.8}
  - name: ice-east
    kind: slippery
    circle: {center: [8.2, 5.0], radius: 0.8}
  - name: mud
    kind: danger
    polygon: [[5.6, 5.6], [7.4, 5.6], [7.4, 7.4], [5.6, 7.4]]
# Many tasks in this world (docs/tasks.md): starts in the lower-left third, targets in the upper-right.
# The world's own start and target above stay its default task; training draws from the training
# part (`env.tasks: true`), evaluation runs the held-out combinations.
tasks:
  starts:
    - {name: south-west, polygon: [[0.5, 0.5], [3.2, 0.5], [3.2, 1.6], [0.5, 1.6]], heading_deg: [0, 90]}
    - {name: west, polygon: [[0.5, 1.6], [2.0, 1.6], [2.0, 3.2], [0.5, 3.2]], heading_deg: [0, 90]}
    - {name: corner, circle: {center: [2.6, 2.6], radius: 0.5}, heading_deg: [0, 90], held_out: true}
  targets:
    - position: [9.0, 9.0]
    - position: [8.0, 9.2]
    - position: [9.2, 8.0]
    - position: [7.0, 9.2]
    - position: [9.2, 7.0]
    - position: [8.2, 8.2]
    - position: [7.6, 8.7]
    - position: [8.7, 7.6]
    - {position: [8.8, 8.5], held_out: true}
    - {position: [7.3, 8.3], held_out: true}
