ramps:
  - {name: up, from: [0, 0, 0], to: [1, 0, 1e308], width: 1}
start: {mode: stand, position: [-2, 0]}
