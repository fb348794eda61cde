# Written by hand for the general policy's test: the target hides behind a long block; the short way
# round is icy, the long way passes a danger pool.
name: detour
description: A 16 x 10 m room; the target behind a long block, ice on the short way round, danger on the long way.
bounds: [[0, 0], [16, 10]]
start:  {position: [2.0, 5.0], heading_deg: 0}
target: {position: [13.5, 5.0], radius: 0.3}
regions:
  - name: block
    kind: obstacle
    polygon: [[9.5, 1.8], [10.7, 1.8], [10.7, 7.6], [9.5, 7.6]]
  - name: ice-short
    kind: slippery
    polygon: [[8.6, 7.6], [11.8, 7.6], [11.8, 10], [8.6, 10]]
  - name: pool
    kind: danger
    circle: {center: [10.1, 0.9], radius: 0.7}
  - name: gravel
    kind: slippery
    circle: {center: [5.5, 3.2], radius: 1.0}
