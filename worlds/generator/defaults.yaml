# The shipped defaults of pmrobot generate-worlds (the same as with no --settings): copy this file,
# change a knob, and pass it as --settings. Each knob is [low, high], drawn uniformly (counts: whole
# numbers, both ends included); docs/worlds.md gives every knob's limits.
#   pmrobot generate-worlds --count 100 --seed 1 -o generated/ --settings worlds/generator/defaults.yaml
width_m: [8, 16]                # the room's width
height_m: [8, 12]               # the room's height
obstacles: [1, 3]               # obstacle regions
slippery: [1, 3]                # slippery regions
danger: [1, 2]                  # danger regions; the first lies across the straight line from start to target
region_size_m: [0.8, 2.4]       # a rectangle's sides, a circle's diameter
danger_on_line: [0.08, 0.2]     # the share of the straight line from start to target that the first danger region covers
circle_share: [0.3, 0.3]        # the chance that a region is a circle (else a rectangle, at a random angle)
task_targets: [3, 3]            # targets in the tasks section (one of them held out)
