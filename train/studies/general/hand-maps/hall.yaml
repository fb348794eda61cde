# Written by hand for the general policy's test (never trained on): an S-shaped hall. The start is in
# the upper left facing down; two long walls make the robot turn twice; danger sits in the inside of
# the second bend and ice on the short cut of the first.
name: hall
description: A 12 x 10 m S-shaped hall, danger at the inside of the second bend, ice on the first bend's short cut.
bounds: [[0, 0], [12, 10]]
start:  {position: [1.5, 8.5], heading_deg: -90}
target: {position: [10.5, 1.5], radius: 0.3}
regions:
  - name: wall-upper
    kind: obstacle
    polygon: [[3.5, 10], [4.2, 10], [4.2, 3.2], [3.5, 3.2]]
  - name: wall-lower
    kind: obstacle
    polygon: [[7.6, 0], [8.3, 0], [8.3, 6.8], [7.6, 6.8]]
  - name: ice-cut
    kind: slippery
    polygon: [[2.2, 1.2], [5.2, 1.2], [5.2, 3.0], [2.2, 3.0]]
  - name: mud-bend
    kind: danger
    circle: {center: [8.0, 8.2], radius: 0.9}
