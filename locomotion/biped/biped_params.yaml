# Tunables of the biped walking mode (locomotion/biped/biped_controller.hpp; docs/biped-walking.md).
# Lengths [m], times [s], angles [rad], speeds [m/s]. Everything else (leg lengths, hip spacing,
# foot size, COM height, mass) is read from the robot model.
biped:
  ramp_time: 1.5          # from the handed-over posture into the walking posture (knees bent)
  leg_extension: 0.88     # hip-to-ankle distance in the walking posture / (thigh + shank), in (0.5, 0.99)
  step_time: 0.4          # one single-support phase
  lift_height: 0.035      # swing sole clearance at mid-swing
  speed: 0.28             # walking speed when the goal gives none (see docs/biped-walking.md: flat speed vs passage)
  max_step_length: 0.13   # forward/backward reach of one step (sole to sole, along the heading)
  max_side_step: 0.05     # sideways displacement of the body per step
  max_step_change: 0.04   # change of the step vector from one step to the next (acceleration)
  foot_gap: 0.04          # least lateral gap between the two soles' edges
  step_width: 0.13        # sole-centre spacing across the heading (0 = the hip spacing 0.16 m); >= foot width + foot_gap
  ankle_gain: 0.6         # COM shift per unit of DCM error (ankle strategy), >= 0
  cop_gain: 4.0           # [1/s] DCM error fed back into the desired centre of pressure (ankle torques)
  trunk_stiffness: 1.0    # hip strategy: support-hip torque per trunk tilt [weight x COM height / rad]
  trunk_damping: 0.1      # ... per tilt rate [weight x COM height x s / rad]
  step_gain: 0.6          # swing target shift per unit of predicted end-of-step DCM error, >= 0
  max_step_adjust: 0.06   # largest swing target shift from the plan, per axis
  freeze_fraction: 0.7    # of the swing after which its target no longer moves
  arm_swing: 0.15         # shoulder pitch amplitude swung against the legs
  arm_abduction: 0.0      # shoulder roll out from the body (the bent elbows keep the hands off the thighs)
  elbow_bend: 1.2         # elbows held bent: forearms forward, hands clear of the thighs, [0, 2.4]
  arm_yaw: 0.0            # shoulder yaw turning the bent forearms in, in front of the body, [0, 1]
  sole_grade: 0.5         # weight of the loaded sole's sensed pitch in the ground grade (rest: two footholds' heights), [0, 1]
  goal_tolerance: 0.08    # distance to the goal at which the robot stops stepping
  settle_time: 1.0        # standing still after the last step before the mode succeeds
  fall_tilt: 0.6          # trunk tilt from upright at which the mode fails (fell)
  fall_height: 0.6        # COM height / walking COM height below which the mode fails (fell)
  # Turning on the spot (a goal's final heading): no hip yaw, so the whole robot must slide on its
  # soles. Standing on both feet it raises its straight arms out sideways, swings them together about
  # the shoulder yaw, speeding up slowly (their reaction below the soles' friction torque) and
  # stopping them quickly at the end of the stroke: their angular momentum goes into the body, which
  # slides round until friction stops it; a slow stroke back, and again.
  turn_arm_roll: 1.5      # shoulder roll raising the straight arms out sideways while turning, [0, 2]
  turn_stroke: 0.8        # shoulder yaw either side of the stroke's middle, (0, 1.2]
  turn_arm_rate: 5.5      # shoulder yaw rate reached at the end of the fast stroke (limit 6 rad/s); the
                          # next strokes' rates aim at the heading left (down to 0.4 of this)
  turn_brake_time: 0.03   # the fast stroke's stop
  turn_return_time: 0.6   # the slow stroke back
  turn_hold_time: 0.2     # after the stop, while the body slides and comes to rest
  heading_tolerance: 0.05 # the turn ends this near the final heading, or when a stroke overshot it
