# The default mloco world, embedded in the binary (format: docs/world-format.md).
# From west to east: a narrow passage between two walls, open ground, a river that ground modes
# cannot cross with two ladders of branches over it (bar1..bar5 at 2.0 m, the brachiation
# command's ladder; low1..low6 at y = 2, low enough to get onto and off from the banks), open
# ground again, and a patch of rough ground.
name: default
bounds: {min: [-8, -4], max: [8, 4]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}

walls:
  - {name: passage_left, from: [-5, 0.3], to: [-3, 0.3], thickness: 0.1, height: 1.5}
  - {name: passage_right, from: [-5, -0.3], to: [-3, -0.3], thickness: 0.1, height: 1.5}

water:
  - {name: river, kind: water, area: {min: [0.3, -4], max: [2.1, 4]}, depth: 1.0}

rough:
  - {name: rocks, area: {min: [3.5, -2], max: [6.5, 2]}, amplitude: 0.06, cell: 0.1, seed: 7}

ladders:
  # bar1..bar5 along +x, 0.6 m apart, each running along y at 2.0 m height.
  - name: bar
    start: [0, 0, 2.0]
    step: [1, 0, 0]
    count: 5
    spacing: 0.6
    direction: [0, 1, 0]
    length: 1.0
    radius: 0.02
  # low1..low6 along +x at y = 2, 0.6 m apart, at the height the robot hooks standing (1.40 m,
  # docs/transitions.md): low1 and low6 stand on the banks, 0.6 m from the water, where it gets on
  # and off the branches; low2..low5 hang over the river.
  - name: low
    start: [-0.3, 2.0, 1.40]
    step: [1, 0, 0]
    count: 6
    spacing: 0.6
    direction: [0, 1, 0]
    length: 1.0
    radius: 0.02

start:
  mode: hang
  branch: bar1
  hands: [left, right]
