# Tunables of the quadruped knuckle-walking mode (locomotion/quadruped/quadruped_controller.hpp),
# documented in docs/walking.md. Lengths [m], angles [rad], times [s], rates [/s]. The stance itself
# is computed from the model's limb lengths (knuckle_stance.hpp); these only shape it.
quadruped:
  stance:
    leg_extension: 0.86   # hip-to-ankle distance over thigh + shank: how much the legs flex
    elbow_flex: 0.40      # the arms stay nearly straight (off the elbow's stop and singularity)
    hand_out: 0.04        # knuckles this far outside the shoulders
    arm_forward: 0.10     # knuckles this far ahead of the shoulders
    foot_forward: -0.02   # soles this far ahead of the hips
    min_foot_width: 0.09  # half distance between the soles, lower and upper bound of the value
    max_foot_width: 0.15  #   derived from the COM (the support diagonals pass through it)
  gait:                   # a trot: diagonal pairs, left fore with right hind
    period: 0.8           # one cycle of both pairs
    duty: 0.6             # the stance share of a limb's cycle (> 0.5: both pairs down in between)
    elbow_flex: 0.6       # the elbows' flex while walking (the stance's 0.4 at rest; ramped in at the start):
                          #   a flexed elbow lifts the knuckle with less elbow travel (swing_timing.hpp)
    step_height: 0.04     # lift of a swinging sole
    fore_lift: 1.0        # a knuckle lifts this share of it (lifting the hand bends the elbow fast)
    speed: 0.4            # default walking speed asked for (the swing timing lowers it to the rate limits)
    max_speed: 0.5
    turn_rate: 0.5        # largest yaw rate
    acceleration: 0.4     # of the commanded speed [m/s^2]
    yaw_acceleration: 1.0 # of the commanded yaw rate [rad/s^2]
    ramp_time: 0.5        # from the handed-over posture into the stance, before the first step
    rate_budget: 0.9      # planned joint rates at most this share of the URDF limits (swing_timing.hpp):
    max_period: 1.2       #   by a longer period, up to this, else by a lower speed
  balance:
    attitude_gain: 0.8    # limb length change per trunk tilt error, per metre of lever
    attitude_filter: 0.03 # time constant of the measured tilt
    ankle_gain_scale: 0.6 # softer ankles, so the soles settle on the ground
    gain_scale: 1.4       # on every joint's PD gains while walking (1: as the PD layer designs them;
                          #   stiffer, the swinging limbs lag less and land where planned)
    turn_gain_scale: 0.4  # and while turning on the spot (the feet sweep sideways against each other)
    shoulder_roll_gain_scale: 0.6  # and on the shoulder rolls' (the arms yield sideways)
  steering:
    heading_gain: 1.5     # yaw rate per heading error
    walk_heading_error: 0.8  # beyond this heading error turn on the spot
    slow_radius: 0.4      # slow down within this distance of the goal point
    cross_track_gain: 1.0 # heading correction per metre off the line (heading goals)
    goal_tolerance: 0.08  # the goal point is reached within this distance
    heading_tolerance: 0.08
    turn_clearance: 0.12  # a turn on the spot sweeps a circle of the stance's reach (the farthest knuckle or
                          #   sole from the COM) plus this (the links' width): with a wall inside it and
    clear_speed: 0.1      #   the way ahead clear (the stance's half width plus this), the robot walks on
                          #   at this speed until the circle is clear (no turning, as a turn while
    clear_heading_error: 0.4  # walking sweeps too), for a heading error at least this large (smaller
                              #   corrections steer on, e.g. along a passage)
    backward_reach: 1.0   # a goal point at most this far behind (more than pi - walk_heading_error off the
                          #   heading; no via points, no final heading) is walked to backward, not turned to (0 = never)
  terrain:                # on the world map's rough areas (looking `look_ahead` ahead):
    rough_step_height: 0.07   # step higher (the default world's rocks stand 6 cm)
    rough_attitude_gain: 0.0  # and let the limbs conform instead of levelling the trunk
    rough_speed: 0.2      # and walk at most this fast
    uneven_gain_scale: 0.7  # a map with uneven ground (rough areas, ramps or patches), the whole episode:
                            #   softer gains than balance.gain_scale, so the limbs yield to the ground,
    uneven_elbow_flex: 0.4  #   and the rest stance's elbows instead of gait.elbow_flex (with the flat
                            #   ground's settings the robot fell on the rocks and on the 10 deg ramps)
    look_ahead: 0.0
    blend_time: 0.1       # the attitude gain changes over this time
    path_margin: 0.15     # a walk with an end: uneven settings only with uneven ground within the
                          #   stance's reach plus this of its way (a walk over open ground on a map
                          #   with rocks elsewhere is not slowed)
