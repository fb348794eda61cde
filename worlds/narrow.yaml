# A narrow passage beside danger: a long wall crosses the map with a 1.2 m passage near its middle,
# edged on both sides by danger, and a wide opening near its far end. The passage is the short way;
# the opening is 4 m longer but keeps far from danger.
name: narrow
description: A wall across the map with a 1.2 m passage between two danger strips, or a wide detour.
bounds: [[0, 0], [14, 10]]
start:  {position: [2, 5], heading_deg: 0}
target: {position: [12, 5], radius: 0.3}
regions:
  - name: wall-south
    kind: obstacle
    polygon: [[6.6, 0], [7.4, 0], [7.4, 4.4], [6.6, 4.4]]
  - name: wall-north
    kind: obstacle
    polygon: [[6.6, 5.6], [7.4, 5.6], [7.4, 8.2], [6.6, 8.2]]
  - name: danger-south
    kind: danger
    polygon: [[5.4, 3.4], [6.6, 3.4], [6.6, 4.4], [5.4, 4.4]]
  - name: danger-north
    kind: danger
    polygon: [[5.4, 5.6], [6.6, 5.6], [6.6, 6.6], [5.4, 6.6]]
  - name: gravel
    kind: slippery
    polygon: [[9, 1], [10.5, 1], [10.5, 4], [9, 4]]
