# A large 30 x 20 m map: several obstacles, ice and danger spread over it. The straight line from start
# to target crosses a rock, a marsh and a danger field; the geodesic time at cruising speed is about
# 28 s, so a fixed 40 s limit would cut most episodes off.
name: large
description: A 30 x 20 m map with four obstacles, three slippery and two danger regions.
bounds: [[0, 0], [30, 20]]
start:  {position: [2, 2], heading_deg: 30}
target: {position: [28, 18], radius: 0.5}
regions:
  - name: rock-a
    kind: obstacle
    polygon: [[7, 4], [10, 4], [10, 7], [7, 7]]
  - name: rock-b
    kind: obstacle
    circle: {center: [16, 11], radius: 1.8}
  - name: ridge
    kind: obstacle
    polygon: [[20, 2], [21, 2], [21, 12], [20, 12]]
  - name: rock-c
    kind: obstacle
    polygon: [[23, 15], [26, 14], [26.5, 16], [24, 17]]
  - name: marsh
    kind: slippery
    polygon: [[11, 6], [15, 6], [15, 10], [11, 10]]
  - name: ice-west
    kind: slippery
    circle: {center: [6, 13], radius: 2.2}
  - name: ice-east
    kind: slippery
    polygon: [[22, 12.5], [28, 12.5], [28, 13.5], [22, 13.5]]
  - name: danger-field
    kind: danger
    polygon: [[17, 13], [21, 13], [21, 16], [17, 16]]
  - name: sinkhole
    kind: danger
    circle: {center: [4.5, 7.5], radius: 1.0}
