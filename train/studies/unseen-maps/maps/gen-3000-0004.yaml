# Drawn by pmrobot generate-worlds: generator seed 3000, world 4, draw 1.
name: gen-3000-0004
description: A generated 15.24 x 8.21 m room (generator seed 3000, world 4).
bounds: [[0, 0], [15.24, 8.21]]
start:  {position: [1.77, 2.12], heading_deg: 21}
target: {position: [12.31, 6.1], radius: 0.3}
regions:
  - name: danger-1
    kind: danger
    circle: {center: [6.86, 4.04], radius: 0.58}
  - name: danger-2
    kind: danger
    polygon: [[10.59, 6.6], [9.38, 7.81], [8.15, 6.57], [9.36, 5.37]]
  - name: obstacle-1
    kind: obstacle
    polygon: [[3.17, 4.02], [3.03, 5.43], [1.81, 5.31], [1.96, 3.89]]
  - name: obstacle-2
    kind: obstacle
    polygon: [[5.1, 4.68], [7.14, 4.99], [6.92, 6.43], [4.88, 6.13]]
  - name: slippery-1
    kind: slippery
    circle: {center: [6.73, 5.43], radius: 0.88}
  - name: slippery-2
    kind: slippery
    polygon: [[5.78, 4.14], [4.88, 4.6], [4.45, 3.76], [5.35, 3.3]]
tasks:
  starts:
    - {name: start-1, polygon: [[1.27, 1.62], [2.07, 1.62], [2.07, 2.42], [1.27, 2.42]], heading_deg: [-24, 66]}
    - {name: start-2, polygon: [[2.07, 2.42], [2.87, 2.42], [2.87, 3.22], [2.07, 3.22]], heading_deg: [-24, 66], held_out: true}
  targets:
    - {position: [12.31, 6.1]}
    - {position: [12.21, 5.51]}
    - {position: [11.77, 6.31], held_out: true}
