# A 0.68 m gate between two walls 0.1 m thick across x = 2 (the opening on y = 0, between the walls'
# boxes), the seeded courses' narrow gates (scripts/course.py), for the biped's gate figures (docs/walking.md).
name: biped_gate
bounds: {min: [-1, -3], max: [6, 3]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}
walls:
  - {name: s, from: [2, -3], to: [2, -0.39], thickness: 0.1, height: 1.5}
  - {name: n, from: [2, 0.39], to: [2, 3], thickness: 0.1, height: 1.5}
start: {mode: stand, position: [0, 0], yaw: 0}
