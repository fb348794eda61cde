# A U-shaped (concave) obstacle opening towards the start: the robot must not be trapped in its
# cup, and pymunk must not fill the cup in (it would, if the polygon were taken as its hull).
name: concave
description: A U-shaped rock between start and target, a slippery strip and a danger pool.
bounds: [[0, 0], [12, 8]]
start:  {position: [1, 4], heading_deg: 0}
target: {position: [11, 4], radius: 0.3}
regions:
  - name: cup
    kind: obstacle
    polygon: [[5, 2], [7, 2], [7, 6], [5, 6], [5, 5.2], [6.2, 5.2], [6.2, 2.8], [5, 2.8]]
  - name: ice-strip
    kind: slippery
    polygon: [[8, 0.5], [9, 0.5], [9, 7.5], [8, 7.5]]
  - name: pool
    kind: danger
    circle: {center: [3, 6.5], radius: 0.8}
