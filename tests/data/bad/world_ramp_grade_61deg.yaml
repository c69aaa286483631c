ramps:
  - {name: cliff, from: [0, 0, 0], to: [1, 0, 1.8], width: 1}
start: {mode: stand, position: [-2, 0]}
