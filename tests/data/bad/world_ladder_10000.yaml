bounds: {min: [-100, -100], max: [7000, 100]}
ladders:
  - {name: bar, start: [0, 0, 2], count: 10000, spacing: 0.6}
start: {mode: hang, branch: bar1, hands: [right]}
