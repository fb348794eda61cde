# Drawn by pmrobot generate-worlds: generator seed 3000, world 3, draw 0.
name: gen-3000-0003
description: A generated 9.19 x 9.04 m room (generator seed 3000, world 3).
bounds: [[0, 0], [9.19, 9.04]]
start:  {position: [1.5, 1.69], heading_deg: 45}
target: {position: [7.72, 7.97], radius: 0.3}
regions:
  - name: danger-1
    kind: danger
    circle: {center: [4.95, 5.18], radius: 0.59}
  - name: obstacle-1
    kind: obstacle
    polygon: [[6.37, 1.82], [6.7, 3.61], [4.83, 3.96], [4.5, 2.16]]
  - name: obstacle-2
    kind: obstacle
    circle: {center: [4, 4.78], radius: 0.55}
  - name: obstacle-3
    kind: obstacle
    polygon: [[8.57, 3.91], [7.59, 5.35], [5.68, 4.05], [6.66, 2.61]]
  - name: slippery-1
    kind: slippery
    circle: {center: [6.02, 3.14], radius: 0.45}
  - name: slippery-2
    kind: slippery
    circle: {center: [6.44, 1.37], radius: 0.91}
tasks:
  starts:
    - {name: start-1, polygon: [[1, 1.19], [1.8, 1.19], [1.8, 1.99], [1, 1.99]], heading_deg: [0, 90]}
    - {name: start-2, polygon: [[1.8, 1.99], [2.6, 1.99], [2.6, 2.79], [1.8, 2.79]], heading_deg: [0, 90], held_out: true}
  targets:
    - {position: [7.72, 7.97]}
    - {position: [8.24, 7.78]}
    - {position: [6.97, 8.42], held_out: true}
