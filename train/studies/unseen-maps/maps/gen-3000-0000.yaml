# Drawn by pmrobot generate-worlds: generator seed 3000, world 0, draw 2.
name: gen-3000-0000
description: A generated 14.85 x 10.07 m room (generator seed 3000, world 0).
bounds: [[0, 0], [14.85, 10.07]]
start:  {position: [1.22, 1.14], heading_deg: 35}
target: {position: [12.47, 9.04], radius: 0.3}
regions:
  - name: danger-1
    kind: danger
    circle: {center: [5.39, 4.07], radius: 0.63}
  - name: obstacle-1
    kind: obstacle
    polygon: [[11.83, 4.34], [11.69, 6.37], [10.65, 6.3], [10.8, 4.27]]
  - name: slippery-1
    kind: slippery
    polygon: [[8.2, 7.44], [8.35, 9.19], [6.47, 9.36], [6.32, 7.61]]
tasks:
  starts:
    - {name: start-1, polygon: [[0.72, 0.64], [1.52, 0.64], [1.52, 1.44], [0.72, 1.44]], heading_deg: [-10, 80]}
    - {name: start-2, polygon: [[1.52, 1.44], [2.32, 1.44], [2.32, 2.24], [1.52, 2.24]], heading_deg: [-10, 80], held_out: true}
  targets:
    - {position: [12.47, 9.04]}
    - {position: [12.05, 8.94]}
    - {position: [13, 8.91], held_out: true}
