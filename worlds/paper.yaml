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
