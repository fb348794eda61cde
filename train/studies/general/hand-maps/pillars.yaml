# Written by hand for the general policy's test: a square room of pillars, the start facing away from
# the target, danger round the target's approach on one side and ice on the other.
name: pillars
description: A 10 x 10 m room of nine pillars; the start faces away; danger and ice flank the approach.
bounds: [[0, 0], [10, 10]]
start:  {position: [1.2, 1.2], heading_deg: 200}
target: {position: [8.8, 8.8], radius: 0.3}
regions:
  - {name: pillar-1, kind: obstacle, circle: {center: [2.8, 3.0], radius: 0.45}}
  - {name: pillar-2, kind: obstacle, circle: {center: [5.0, 2.6], radius: 0.45}}
  - {name: pillar-3, kind: obstacle, circle: {center: [7.4, 3.0], radius: 0.45}}
  - {name: pillar-4, kind: obstacle, circle: {center: [3.0, 5.2], radius: 0.45}}
  - {name: pillar-5, kind: obstacle, circle: {center: [5.2, 5.0], radius: 0.45}}
  - {name: pillar-6, kind: obstacle, circle: {center: [7.2, 5.4], radius: 0.45}}
  - {name: pillar-7, kind: obstacle, circle: {center: [2.6, 7.4], radius: 0.45}}
  - {name: pillar-8, kind: obstacle, circle: {center: [5.0, 7.6], radius: 0.45}}
  - name: mud
    kind: danger
    polygon: [[6.0, 6.4], [7.6, 6.4], [7.6, 7.6], [6.0, 7.6]]
  - name: ice
    kind: slippery
    polygon: [[7.9, 5.8], [9.6, 5.8], [9.6, 7.6], [7.9, 7.6]]
