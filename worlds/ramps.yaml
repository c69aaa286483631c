# A 10 degree ramp up to a landing 0.3 m high and a 10 degree ramp down on the far side
# (docs/world-format.md, "ramps[]"). Runs are 0.3 / tan(10 deg) = 1.70138 m.
name: ramps
bounds: {min: [-2, -3], max: [7, 3]}
ground: {enabled: true, height: 0.0, friction: 1.0}

ramps:
  - {name: up,   from: [0.0, 0, 0.0],     to: [1.70138, 0, 0.3], width: 1.2}
  - {name: down, from: [2.70138, 0, 0.3], to: [4.40276, 0, 0.0], width: 1.2}

patches:
  - {name: landing, area: {min: [1.70138, -0.6], max: [2.70138, 0.6]}, top: 0.3}

start:
  mode: stand
  position: [-1, 0]
