branches:
  - {name: bar1, center: [0, 0, 2], direction: [1e155, 1e155, 0], length: 1.0}
