# Tunables of the biped walking mode (locomotion/biped/biped_controller.hpp; docs/biped-walking.md).
# Lengths [m], times [s], angles [rad], speeds [m/s]. Everything else (leg lengths, hip spacing,
# foot size, COM height, mass) is read from the robot model.
biped:
  ramp_time: 1.5          # from the handed-over posture into the walking posture (knees bent)
  leg_extension: 0.88     # hip-to-ankle distance in the walking posture / (thigh + shank), in (0.5, 0.99)
  step_time: 0.4          # one single-support phase
  lift_height: 0.035      # swing sole clearance at mid-swing
  speed: 0.25             # walking speed when the goal gives none (0.32 walks 0.18 m/s but needs 0.76 m passages)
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
