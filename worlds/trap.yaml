# A concave trap: a U-shaped shelf whose cup faces the start and holds the straight line to the
# target, an icy aisle across the whole map, a danger patch on the aisle and a slippery puddle. An
# attraction-repulsion potential field settles in the cup.
name: trap
description: A 20 x 15 m warehouse with a U-shaped shelf facing the start, an icy aisle, a danger patch and a puddle.
bounds: [[0, 0], [20, 15]]
start:  {position: [2, 7.5], heading_deg: 0}
target: {position: [18, 7.5], radius: 0.4}
regions:
  - name: shelf
    kind: obstacle
    polygon: [[8, 4], [12, 4], [12, 11], [8, 11], [8, 10], [11, 10], [11, 5], [8, 5]]
  - name: aisle
    kind: slippery
    polygon: [[13.5, 0], [15, 0], [15, 15], [13.5, 15]]
  - name: spill
    kind: danger
    polygon: [[13.5, 6], [15, 6], [15, 9], [13.5, 9]]
  - name: puddle
    kind: slippery
    circle: {center: [5, 11.5], radius: 1.2}
