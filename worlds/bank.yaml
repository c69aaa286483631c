# A river bank with a low branch: the robot stands on the bank below branch `bank`, low enough to
# hook standing (mode ground_to_hang; docs/world-format.md "Getting onto and off the branches"),
# and a ladder of branches at the same height leads over the river to a low branch on the far
# bank (`far_bank`), where it can get down again (hang_to_biped, hang_to_quadruped).
name: bank
bounds: {min: [-4, -3], max: [6, 3]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}

water:
  - {name: river, kind: water, area: {min: [0.4, -3], max: [2.0, 3]}, depth: 1.0}

branches:
  - {name: bank, center: [0, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}
  - {name: far_bank, center: [2.4, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}

ladders:
  # over the river, 0.6 m apart, at the bank branch's height
  - name: bar
    start: [0.6, 0, 1.40]
    step: [1, 0, 0]
    count: 3
    spacing: 0.6
    direction: [0, 1, 0]
    length: 1.0
    radius: 0.02

# Standing on the bank below the branch, facing the river.
start: {mode: stand, position: [0.0, 0], yaw: 0}
