# A short 10 degree ramp up to a 0.15 m landing and a 10 degree ramp down on its far side, for the
# quadruped's slope test and the slope figures of docs/walking.md. Runs are 0.15 / tan(10 deg) =
# 0.85069 m; the landing is 0.6 m long.
name: ramp10
bounds: {min: [-3, -3], max: [6, 3]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}

ramps:
  - {name: up,   from: [0.0, 0, 0.0],     to: [0.85069, 0, 0.15], width: 1.2}
  - {name: down, from: [1.45069, 0, 0.15], to: [2.30138, 0, 0.0], width: 1.2}

patches:
  - {name: landing, area: {min: [0.85069, -0.6], max: [1.45069, 0.6]}, top: 0.15}

start: {mode: stand, position: [-0.8, 0], yaw: 0}
