# Drawn by pmrobot generate-worlds: generator seed 3000, world 1, draw 1.
name: gen-3000-0001
description: A generated 13.83 x 10.52 m room (generator seed 3000, world 1).
bounds: [[0, 0], [13.83, 10.52]]
start:  {position: [1.43, 1.62], heading_deg: 32}
target: {position: [12.65, 8.71], radius: 0.3}
regions:
  - name: danger-1
    kind: danger
    circle: {center: [7.67, 5.56], radius: 0.76}
  - name: danger-2
    kind: danger
    circle: {center: [8.71, 6.18], radius: 0.78}
  - name: obstacle-1
    kind: obstacle
    polygon: [[11.59, 4.34], [12.73, 4.85], [12.28, 5.86], [11.14, 5.35]]
  - name: obstacle-2
    kind: obstacle
    circle: {center: [4.89, 4.99], radius: 0.56}
  - name: slippery-1
    kind: slippery
    polygon: [[9.94, 8.94], [9.19, 9.53], [8.51, 8.66], [9.26, 8.08]]
  - name: slippery-2
    kind: slippery
    polygon: [[5.52, 1.51], [3.99, 2.14], [3.59, 1.19], [5.13, 0.56]]
tasks:
  starts:
    - {name: start-1, polygon: [[0.93, 1.12], [1.73, 1.12], [1.73, 1.92], [0.93, 1.92]], heading_deg: [-13, 77]}
    - {name: start-2, polygon: [[1.73, 1.92], [2.53, 1.92], [2.53, 2.72], [1.73, 2.72]], heading_deg: [-13, 77], held_out: true}
  targets:
    - {position: [12.65, 8.71]}
    - {position: [13.38, 9.3]}
    - {position: [13.27, 8.11], held_out: true}
