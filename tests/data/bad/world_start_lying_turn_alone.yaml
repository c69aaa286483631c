# A stand start turned about the long axis without saying which side it lies on.
name: bad_lying_turn
ground: {enabled: true, height: 0.0, friction: 1.0}
start: {mode: stand, position: [0, 0], lying_turn: 0.5}
