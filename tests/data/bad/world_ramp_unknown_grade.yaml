ramps:
  - {name: up, from: [0, 0, 0], to: [1, 0, 0.1], grade: 10}
start: {mode: stand, position: [-2, 0]}
