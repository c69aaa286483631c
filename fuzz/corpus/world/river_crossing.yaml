name: river_crossing
bounds: {min: [-8, -4], max: [8, 4]}   # extent of the world in the ground plane
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}

patches:                               # raised flat boxes
  - {name: step, area: {min: [-7, -1], max: [-6, 1]}, top: 0.15}

rough:                                 # heightfields of seeded noise
  - {name: rocks, area: {min: [3.5, -2], max: [6.5, 2]}, amplitude: 0.06, cell: 0.1, seed: 7}

walls:                                 # vertical walls; two make a narrow passage
  - {name: passage_left,  from: [-5, 0.3],  to: [-3, 0.3],  thickness: 0.1, height: 1.5}
  - {name: passage_right, from: [-5, -0.3], to: [-3, -0.3], thickness: 0.1, height: 1.5}

water:                                 # regions without ground support
  - {name: river, kind: water, area: {min: [0.3, -4], max: [2.1, 4]}, depth: 1.0}
  - {name: ditch, kind: gap,   area: {min: [7.0, -4], max: [7.4, 4]}}

branches:                              # single branches (solid cylinders)
  - {name: perch, center: [-1, 0, 1.9], direction: [0, 1, 0], length: 1.2, radius: 0.025}

ladders:
  - name: bar                          # even ladder: bar1..bar5, 0.6 m apart along +x
    start: [0, 0, 2.0]
    step: [1, 0, 0]
    count: 5
    spacing: 0.6
    direction: [0, 1, 0]
    length: 1.0
    radius: 0.02
  - name: vine                         # uneven ladder: vine1..vine4 with gaps 0.5, 0.8, 0.4
    start: [3, 0, 2.0]
    spacings: [0.5, 0.8, 0.4]
    heights: [0, 0.1, -0.05, 0.2]      # z offset of each branch from start

start:
  mode: hang
  branch: bar1
  hands: [left, right]
