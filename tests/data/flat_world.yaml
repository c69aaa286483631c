# A flat, open world for the walking tests and the figures of docs/walking.md.
name: flat
bounds: {min: [-20, -20], max: [20, 20]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}
start: {mode: stand, position: [0, 0], yaw: 0}
