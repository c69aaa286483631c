branches:
  - {name: bar1, center: [0, 0, 2], radius: 1e308}
