# A lying start turned further than a quarter turn (that is another side: name it).
name: bad_lying_turn
ground: {enabled: true, height: 0.0, friction: 1.0}
start: {mode: stand, position: [0, 0], lying: left, lying_turn: 2.0}
