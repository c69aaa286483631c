# A ditch crossed by three gaps of 0.53 m (issue 10's short spacings): low branches on each bank and two
# over the water, all at the height the robot hooks standing. `mloco traverse --world worlds/ditch_short.yaml
# --from -1,0 --to 2.7,0` (docs/brachiation.md, "The free hand after a catch").
name: ditch_short
bounds: {min: [-3, -2], max: [4, 2]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}
water:
  - {name: ditch, kind: water, area: {min: [0.4, -2], max: [1.19, 2]}, depth: 1.0}
branches:
  - {name: bank, center: [0, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}
  - {name: mid1, center: [0.53, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}
  - {name: mid2, center: [1.06, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}
  - {name: far_bank, center: [1.59, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}
start: {mode: stand, position: [-1.0, 0], yaw: 0}
