branches:
  - {name: bar1, center: [0, 0, 2], length: 1.0, radius: 0.02}
  - {name: far, center: [3, 3, 9], length: 1.0, radius: 0.02}
start: {mode: hang, branch: bar1, second_branch: far, hands: [right, left]}
