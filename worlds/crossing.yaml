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
