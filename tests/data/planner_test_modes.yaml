# The planner tests' mode set: the designed (uncalibrated) mode models of mloco's first planner, fixed here
# so that tests of the planner's search do not move when the controllers and their calibration do.
modes:
  - name: biped
    kind: ground
    footprint: {shape: cylinder, radius: 0.18, height: 1.0}
    speed: {ground: 0.5, rough: 0.12}
    max_slope: 0.35
    max_step: 0.08
  - name: quadruped
    kind: ground
    footprint: {shape: box, length: 0.8, width: 0.6, height: 0.7}
    speed: {ground: 0.6, rough: 0.4}
    max_slope: 0.5
    max_step: 0.12
  - name: brachiation
    kind: branch
    footprint: {shape: cylinder, radius: 0.25, height: 1.0}
    branch_speed: 0.8
    reach: 0.9           # largest distance between two grasps
    grasp_height: [1.6, 2.3]  # branch height above the ground that can be grasped standing below it
    grasp_spacing: 0.25  # grasp points along a branch
    max_branch_radius: 0.02375  # gorilla2's hook: half its palm-finger opening (mloco info)

# Per ordered pair of modes: the time a change takes and the terrain classes it may happen on. A change
# to or from the branch mode happens below a grasp point that can be reached from the ground.
transitions:
  - {from: biped, to: quadruped, time: 2.0, on: [ground]}
  - {from: quadruped, to: biped, time: 2.0, on: [ground]}
  - {from: biped, to: brachiation, time: 3.0, on: [ground]}
  - {from: brachiation, to: biped, time: 2.0, on: [ground]}
  - {from: quadruped, to: brachiation, time: 4.0, on: [ground]}
  - {from: brachiation, to: quadruped, time: 3.0, on: [ground]}
