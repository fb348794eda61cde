# Written by hand for the general policy's test: a band of danger across the room with a dry ford
# (a 1.4 m gap between two danger strips) off the straight line, and ice on the far bank.
name: ford
description: A 14 x 8 m room crossed by danger, with a dry ford off the straight line and ice beyond.
bounds: [[0, 0], [14, 8]]
start:  {position: [1.5, 4.0], heading_deg: 90}
target: {position: [12.5, 4.0], radius: 0.3}
regions:
  - name: river-south
    kind: danger
    polygon: [[6.2, 0], [7.4, 0], [7.4, 5.2], [6.2, 5.2]]
  - name: river-north
    kind: danger
    polygon: [[6.2, 6.6], [7.4, 6.6], [7.4, 8], [6.2, 8]]
  - name: ice-bank
    kind: slippery
    polygon: [[8.4, 2.5], [10.6, 2.5], [10.6, 7.0], [8.4, 7.0]]
  - name: rock
    kind: obstacle
    circle: {center: [3.8, 4.3], radius: 0.6}
