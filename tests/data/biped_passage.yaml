# The default world's narrow passage (two walls 0.1 m thick whose inner faces are 0.5 m apart,
# 2 m long) on open flat ground, for the biped's passage test and figures (docs/biped-walking.md).
name: biped_passage
bounds: {min: [-3, -3], max: [8, 3]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}

walls:
  - {name: passage_left,  from: [1, 0.3],  to: [3, 0.3],  thickness: 0.1, height: 1.5}
  - {name: passage_right, from: [1, -0.3], to: [3, -0.3], thickness: 0.1, height: 1.5}

start: {mode: stand, position: [0, 0], yaw: 0}
