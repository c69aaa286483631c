# Open flat ground, 40 m x 40 m, the robot standing at the origin: a world to try the walking modes in
# (`mloco walk --world worlds/flat.yaml --mode biped --distance 3`).
name: flat
bounds: {min: [-20, -20], max: [20, 20]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}
start: {mode: stand, position: [0, 0], yaw: 0}
