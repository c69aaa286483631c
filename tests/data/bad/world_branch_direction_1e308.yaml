branches:
  - {name: bar1, center: [0, 0, 2], direction: [0, 1e308, 0], length: 1.0}
