# A ditch 0.6 m wide with a low branch on each bank and one over the water, all at the height the
# robot hooks standing (docs/transitions.md): the supervisor's smallest brachiation crossing
# (docs/supervisor.md), `mloco traverse --world worlds/ditch.yaml --from -1,0 --to 2.5,0`.
name: ditch
bounds: {min: [-3, -2], max: [4, 2]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}

water:
  - {name: ditch, kind: water, area: {min: [0.4, -2], max: [1.0, 2]}, depth: 1.0}

branches:
  - {name: bank, center: [0, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}
  - {name: mid, center: [0.7, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}
  - {name: far_bank, center: [1.4, 0, 1.40], direction: [0, 1, 0], length: 1.0, radius: 0.02}

# Standing west of the ditch, facing it.
start: {mode: stand, position: [-1.0, 0], yaw: 0}
