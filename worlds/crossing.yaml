# Every route crosses some terrain: a slippery band spans the whole height of the map between start
# and target, so no route avoids it; a danger patch covers the band where the straight line crosses
# it, and a mud band (torque x 0.5) lies across the north half.
name: crossing
description: A slippery band across the whole map that every route must cross, with danger on the straight line.
bounds: [[0, 0], [14, 9]]
start:  {position: [1.5, 1.5], heading_deg: 20}
target: {position: [12.5, 7.5], radius: 0.3}
regions:
  - name: band
    kind: slippery
    polygon: [[6, 0], [8, 0], [8, 9], [6, 9]]
  - name: ford
    kind: danger
    polygon: [[6, 3.5], [8, 3.5], [8, 5.5], [6, 5.5]]
  - name: mud
    kind: slippery
    torque_scale: 0.5
    polygon: [[9, 6], [14, 6], [14, 9], [9, 9]]
  - name: boulder
    kind: obstacle
    circle: {center: [10, 4], radius: 0.8}
# Many tasks in this world (docs/tasks.md): starts west of the band, targets east of it; every route
# crosses the band. The world's own start and target above stay its default task.
tasks:
  starts:
    - {name: south-west, polygon: [[0.5, 0.5], [3.5, 0.5], [3.5, 4.0], [0.5, 4.0]], heading_deg: [-30, 60]}
    - {name: north-west, polygon: [[0.5, 4.0], [3.5, 4.0], [3.5, 8.5], [0.5, 8.5]], heading_deg: [-60, 30], held_out: true}
  targets:
    - position: [12.5, 7.5]
    - position: [12.5, 2.0]
    - position: [13.0, 4.5]
    - position: [11.5, 1.0]
    - position: [12.0, 5.5]
    - position: [13.2, 8.3]
    - position: [11.0, 7.2]
    - position: [13.2, 1.2]
    - {position: [12.0, 3.0], held_out: true}
    - {position: [11.8, 8.2], held_out: true}
