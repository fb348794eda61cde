# Overlapping regions: where two cover the same ground the lowest torque scale applies
# (the ice over the bog counts as bog, 0.2; the custom slush 0.5 over the ice counts as 0.5).
name: overlap
description: Slippery and danger regions that overlap, and a custom torque scale.
bounds: [[-5, -5], [5, 5]]
start:  {position: [-4, -4], heading_deg: 45}
target: {position: [4, 4], radius: 0.4}
robot:  {footprint_radius: 0.3}
regions:
  - name: pillar
    kind: obstacle
    circle: {center: [-2, 2], radius: 0.6}
  - name: ice
    kind: slippery
    polygon: [[-2, -2], [2, -2], [2, 2], [-2, 2]]
  - name: bog
    kind: danger
    circle: {center: [1.5, 1.5], radius: 1.2}
  - name: slush
    kind: slippery
    torque_scale: 0.5
    polygon: [[-3, -1], [0, -1], [0, 0], [-3, 0]]
