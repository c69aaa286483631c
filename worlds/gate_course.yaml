# A ground course for `mloco traverse` (docs/supervisor.md): rocks across the whole width, which only
# the quadruped crosses, then a wall whose gate (0.68 m between its faces) only the biped fits through
# (the measured footprints: planner/default_modes.yaml), then open ground. West to east the planner
# sends the robot over the rocks on four limbs, stands it up at the gate, and down again beyond it.
name: gate_course
bounds: {min: [-1, -3], max: [13, 3]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}
rough:
  - {name: rocks, area: {min: [2, -3], max: [4.5, 3]}, amplitude: 0.06, cell: 0.1, seed: 11}
walls:
  - {name: gate_north, from: [7.5, 0.39], to: [7.5, 3], thickness: 0.1, height: 1.5}
  - {name: gate_south, from: [7.5, -0.39], to: [7.5, -3], thickness: 0.1, height: 1.5}
start: {mode: stand, position: [0, 0], yaw: 0}
