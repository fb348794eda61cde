# Many regions: six obstacles, four slippery and three danger regions scattered over a 16 x 12 m map.
name: many
description: Thirteen regions of every kind scattered between start and target.
bounds: [[0, 0], [16, 12]]
start:  {position: [1, 1], heading_deg: 30}
target: {position: [15, 11], radius: 0.3}
regions:
  - {name: post-a, kind: obstacle, circle: {center: [4, 3], radius: 0.6}}
  - {name: post-b, kind: obstacle, circle: {center: [7, 7], radius: 0.7}}
  - {name: crate-a, kind: obstacle, polygon: [[9, 2], [11, 2], [11, 3.5], [9, 3.5]]}
  - {name: crate-b, kind: obstacle, polygon: [[3, 8], [5, 8], [5, 9], [3, 9]]}
  - {name: crate-c, kind: obstacle, polygon: [[12, 6], [13.5, 6], [13.5, 8.5], [12, 8.5]]}
  - {name: post-c, kind: obstacle, circle: {center: [10, 10], radius: 0.5}}
  - {name: ice-a, kind: slippery, circle: {center: [6, 4.5], radius: 1.2}}
  - {name: ice-b, kind: slippery, polygon: [[8, 8.5], [10.5, 8.5], [10.5, 11], [8, 11]]}
  - {name: ice-c, kind: slippery, polygon: [[13, 2], [15, 2], [15, 4.5], [13, 4.5]]}
  - {name: slush, kind: slippery, torque_scale: 0.5, circle: {center: [2, 5.5], radius: 1.0}}
  - {name: pit-a, kind: danger, circle: {center: [8.5, 5.5], radius: 1.0}}
  - {name: pit-b, kind: danger, polygon: [[11, 9], [13, 9], [13, 10.5], [11, 10.5]]}
  - {name: pit-c, kind: danger, circle: {center: [14.5, 8], radius: 0.6}}
