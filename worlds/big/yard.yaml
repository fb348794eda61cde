name: yard
description: A 200 x 200 m yard with a few regions, to show large maps train at a coarser field resolution.
bounds: [[0, 0], [200, 200]]
start: {position: [10, 10], heading_deg: 45}
target: {position: [60, 55], radius: 1.0}
regions:
  - {name: shed, kind: obstacle, polygon: [[25, 20], [40, 20], [40, 35], [25, 35]]}
  - {name: ice, kind: slippery, circle: {center: [45, 45], radius: 6}}
  - {name: pond, kind: danger, polygon: [[15, 40], [30, 40], [30, 50], [15, 50]]}
  - {name: silo, kind: obstacle, circle: {center: [120, 120], radius: 10}}
