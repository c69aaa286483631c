walls: [{from: [1, 1], to: [2, 1], height: 1e308}]
branches:
  - {name: bar1, center: [0, 0, 2], length: 1.0, radius: 0.02}
start: {mode: hang, branch: bar1, hands: [right]}
