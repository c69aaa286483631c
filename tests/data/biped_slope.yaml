# A 5 degree ramp up to a 1 m landing 0.1 m high and a 5 degree ramp down on the far side, for the
# biped's slope test and figures (docs/biped-walking.md). Runs are 0.1 / tan(5 deg) = 1.14301 m.
name: biped_slope
bounds: {min: [-3, -3], max: [8, 3]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}

ramps:
  - {name: up,   from: [0.5, 0, 0.0],     to: [1.64301, 0, 0.1], width: 1.2}
  - {name: down, from: [2.64301, 0, 0.1], to: [3.78602, 0, 0.0], width: 1.2}

patches:
  - {name: landing, area: {min: [1.64301, -0.6], max: [2.64301, 0.6]}, top: 0.1}

start: {mode: stand, position: [0, 0], yaw: 0}
