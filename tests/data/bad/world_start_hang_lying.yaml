# `lying` applies to a stand start only.
name: bad_hang_lying
ground: {enabled: true, height: 0.0, friction: 1.0}
branches:
  - {name: b1, center: [0, 0, 2.0], direction: [0, 1, 0], length: 1.0, radius: 0.02}
start: {mode: hang, branch: b1, lying: back}
