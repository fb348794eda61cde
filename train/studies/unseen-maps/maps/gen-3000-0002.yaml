# Drawn by pmrobot generate-worlds: generator seed 3000, world 2, draw 0.
name: gen-3000-0002
description: A generated 11.89 x 9.67 m room (generator seed 3000, world 2).
bounds: [[0, 0], [11.89, 9.67]]
start:  {position: [1.01, 1.07], heading_deg: 32}
target: {position: [10.6, 7.15], radius: 0.3}
regions:
  - name: danger-1
    kind: danger
    circle: {center: [4.49, 3.28], radius: 0.88}
  - name: danger-2
    kind: danger
    polygon: [[3.87, 6.76], [2.01, 7.08], [1.66, 5.04], [3.52, 4.72]]
  - name: obstacle-1
    kind: obstacle
    polygon: [[7.29, 3.13], [7.95, 3.62], [7.29, 4.52], [6.63, 4.03]]
  - name: slippery-1
    kind: slippery
    circle: {center: [3.7, 1.51], radius: 0.42}
  - name: slippery-2
    kind: slippery
    polygon: [[1.76, 5.53], [3.07, 6.5], [2.24, 7.62], [0.93, 6.65]]
tasks:
  starts:
    - {name: start-1, polygon: [[0.51, 0.57], [1.31, 0.57], [1.31, 1.37], [0.51, 1.37]], heading_deg: [-13, 77]}
    - {name: start-2, polygon: [[1.31, 1.37], [2.11, 1.37], [2.11, 2.17], [1.31, 2.17]], heading_deg: [-13, 77], held_out: true}
  targets:
    - {position: [10.6, 7.15]}
    - {position: [10.28, 7.41]}
    - {position: [11.45, 7.08], held_out: true}
