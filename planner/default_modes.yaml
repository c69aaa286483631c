# Locomotion modes as the planner sees them (docs/planner.md). Lengths [m], speeds [m/s], angles [rad],
# times [s]. Ground modes list a speed per terrain class (missing = 0 = cannot go there); obstacle and
# out_of_bounds are never traversable. The branch mode moves along the branch network only.
# Measured by `mloco calibrate --runs 5 --seed 1` (docs/calibration.md): 471 episodes and trials.
# Each measured figure's comment says how and over how many runs.
modes:
  - name: biped
    kind: ground
    footprint: {shape: cylinder, radius: 0.28, height: 1}  # narrowest passage walked through: 0.66 m 4/5
    margin: 0.05
    speed: {ground: 0.1468}  # flat: median between x = 1 and 5.8 m, 5/5 reached; rough: median between x = 1.6 and 4.4 m, 0/5 reached
    max_slope: 0  # 5 deg 0/5
    max_step: 0  # 2 cm 0/5
    # turn rate 0.2542 rad/s (half a turn on the spot, 4/5 turned; the planner does not charge turns)
  - name: quadruped
    kind: ground
    footprint: {shape: box, length: 0.8, width: 0.6, height: 0.7}  # narrowest passage walked through: 0.7 m 5/5
    # straight through a 2 m corridor it walks 0.54 m (0.56-0.7 m 5/5 each, 0.54 m 4/5, 0.52 m 3/5; `mloco
    # calibrate --modes quadruped --no-brachiation --no-transitions --passage-only`, 50 episodes); not the
    # footprint: planned at width 0.44 its arms touched wall ends in turns (docs/calibration.md)
    margin: 0.05
    speed: {ground: 0.2735, rough: 0.1634}  # flat: median between x = 1 and 5.8 m, 5/5 reached; rough: median between x = 1.6 and 4.4 m, 5/5 reached
    max_slope: 0.1745  # 5 deg 5/5, 10 deg 5/5, 15 deg 0/5 (soles to the grade, docs/walking.md; before 4/5, 4/5)
    max_step: 0.02  # 2 cm 5/5, 4 cm 3/5 (before 0/5)
    # turn rate 0.1971 rad/s (half a turn on the spot, 5/5 turned; the planner does not charge turns)
  - name: brachiation
    kind: branch
    footprint: {shape: cylinder, radius: 0.25, height: 1}
    margin: 0.05
    branch_speed: 0.04794  # sidehand: spacing / gap time, median (18 caught gaps; gap time 15.5 s, 2 learning trials)
    reach: 1  # sidehand: 0.5 m 3/3, 0.6 m 3/3, 0.7 m 3/3, 0.8 m 3/3, 0.9 m 3/3, 1 m 3/3
    grasp_height: [1.4, 1.4]  # got onto a branch from standing below it: 1.3 m 0/5, 1.32 m 0/5, 1.34 m 0/5, 1.36 m 0/5, 1.38 m 0/5, 1.4 m 5/5, 1.42 m 3/5, 1.44 m 0/5, 1.46 m 0/5, 1.48 m 0/5, 1.5 m 0/5
    grasp_spacing: 0.25
    max_branch_radius: 0.02375  # the hook's geometry (mloco info)

# Per ordered pair of modes: the time a change takes and the terrain classes it may happen on. A
# change to or from the branch mode happens below a grasp point that can be reached from the ground.
# A measured time is the median of the runs that succeeded; a change most runs do not make is left
# out, so that the planner does not plan it.
#   left out: quadruped -> brachiation (0/5 succeeded below a branch 1.4 m high)
transitions:
  - {from: biped, to: quadruped, time: 2.663, on: [ground]}  # 5/5 succeeded
  - {from: quadruped, to: biped, time: 2.7, on: [ground]}  # 5/5 succeeded
  - {from: biped, to: brachiation, time: 4.731, on: [ground]}  # 5/5 succeeded below a branch 1.4 m high
  - {from: brachiation, to: biped, time: 2.874, on: [ground]}  # 5/5 succeeded from the hang ground -> hang leaves below a branch 1.4 m high
  - {from: brachiation, to: quadruped, time: 5.075, on: [ground]}  # 5/5 succeeded from the hang ground -> hang leaves below a branch 1.4 m high
