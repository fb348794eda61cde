# A room split by a wall with one 1.8 m gap. A danger pit lies just before the gap, off the straight
# line's side, and a slippery patch behind it: the robot must find the gap (the straight line to the
# target runs into the wall), pass the pit without entering it, and choose around or across the ice.
name: gap
description: A 16 x 8 m room split by a wall with a 1.8 m gap; a danger pit before the gap, ice behind it.
bounds: [[0, 0], [16, 8]]
start:  {position: [1.5, 2], heading_deg: 0}
target: {position: [14.5, 2], radius: 0.3}
regions:
  - name: wall-south
    kind: obstacle
    polygon: [[7.6, 0], [8.4, 0], [8.4, 4.6], [7.6, 4.6]]
  - name: wall-north
    kind: obstacle
    polygon: [[7.6, 6.4], [8.4, 6.4], [8.4, 8], [7.6, 8]]
  - name: pit
    kind: danger
    polygon: [[5.2, 3.6], [6.8, 3.6], [6.8, 5.0], [5.2, 5.0]]
  - name: ice
    kind: slippery
    polygon: [[9.4, 2.2], [11.8, 2.2], [11.8, 6.8], [9.4, 6.8]]
