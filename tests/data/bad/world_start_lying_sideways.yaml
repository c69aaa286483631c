# A stand start lying on an unknown side.
name: bad_lying
ground: {enabled: true, height: 0.0, friction: 1.0}
start: {mode: stand, position: [0, 0], lying: sideways}
