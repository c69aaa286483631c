# Tunables of the hang transitions (locomotion/transitions/ground_to_hang.hpp, hang_to_ground.hpp;
# docs/transitions.md "Hanging"). Times [s], lengths [m], angles [rad], rates [rad/s or m/s].
# Lengths of the reach are in the branch's frame: "ahead" along the robot's facing direction
# across the branch, "above" up; the grip point is the hook's (its link in the semantics).
ground_to_hang:
  rise_time: 1.5        # knuckle start: up into the stand, arms down
  forward_time: 1.0     # arms raised forward to horizontal, the robot leaning back over its feet
  raise_time: 1.0       # arms on up overhead, hands ahead of the branch, upright again
  hook_time: 0.7        # hands back over the branch (under the finger) to the hook's middle
  servo_gain: 6.0       # hand servo (hook until held): shoulder pitch rate per error [1/s]
  servo_rate: 0.6       #   at most this [rad/s]
  lower_time: 1.0       # knees bend: the body sinks, the branch enters the hooks
  tuck_time: 1.0        # both hooks hold: legs fold up, the feet leave the ground
  settle_time: 0.5      # arms to the hanging posture
  entry_ahead: 0.11     # grip point ahead of the branch axis at the end of the raise (the hooks come
                        # in from the sides, clear of the branch)
  entry_above: 0.077    # grip point above the branch axis while it passes under the finger
  hook_ahead: 0.012     # the grip point ahead of the axis at the end of the hook: the middle of the
                        # window from which the palm's and the finger's lower corners guide the
                        # branch into the hook as the body sinks (about -0.02 to +0.045)
  sink_crouch: 1.2      # the sink bends the legs towards this crouch [rad] over lower_time; it ends
                        #   when both hooks hold, on the way (no fixed depth)
  tuck_crouch: 1.1      # the folded legs: hip -c, knee 2c, ankle -c (the feet below the hips)
  shoulder_gain: 0.1    # settle: shoulder pitch PD gains scaled by this (soft shoulders)
  shoulder_damping: 8.0 # settle: extra shoulder pitch damping [N m s/rad]
  gimbal_zone: 0.9      # shoulder pitch within this of -90 deg: the shoulder yaw and roll axes
  gimbal_gain: 0.25     #   nearly line up; their PD gains are scaled by gimbal_gain (no chatter)
  ankle_feedforward: 1.0 # standing: this share of the weight's moment about the soles fed forward
                        #   to the ankles (0 = the ankles' PD alone)
  ankle_damping: 6.0    # standing: ankle torque against the trunk's pitch rate [N m s/rad]
  still_rate: 0.35      # hanging still: trunk rate below this
  still_time: 0.5       # ... for this long
  timeout: 6.0          # fail (timeout) when not hanging still by then (not counting a miss's way back)
  finger_preload: 0.3   # a miss's back-out: the open fingers pressed on their stops by this share of
                        #   their effort limit (brachiation's grasp.finger_preload), so the hands meeting
                        #   the branch do not swing them on their joints (not in the approach: it changes
                        #   every get-on's state, docs/transitions.md)
  below_axis: 0.03      # a miss: the grip points this far below the branch axis (the hook's enclosure
                        #   reaches 2.5 cm below the grip point: the hands went down past the branch); or
  unload_share: 0.25    #   the soles carry less than this share of the weight with a hook still
  unload_time: 0.1      #   open, for this long (the crouch lifts the feet, the hands on the branch or one
                        #   hook carry the body): the sink stops, the legs go back to the crouch the sink
  unsink_time: 1.0      #   started from over this time; once the soles carry stand_share of the weight
  stand_share: 0.5      #   (low-passed over unload_time) the hooks open; the crouch is servoed until the
  level_tolerance: 0.005 #  grip points are this near entry_above (the passage is 6.5 - 9 cm over the axis),
                        #   then the hands go back ahead of the branch (hook_time, the raise's end,
                        #   servoed) and, once both are
  clear_ahead: 0.06     #   this far ahead of its axis (beyond the hook's window), the arms come down in
                        #   front (raise_time, forward_time); the mode fails (missed grasp) standing
hang_to_ground:
  reach_time: 0.5       # legs from the hang into the landing posture, still holding
  land_flex: 0.3        # hip flex of the landing posture (knee twice, ankle keeps the sole level)
  absorb_flex: 0.6      # ... of the crouch the legs take on touchdown
  absorb_time: 0.35     # touchdown to crouch
  forward_time: 0.5     # arms from overhead to horizontal in front
  down_time: 0.7        # arms down, legs up into the stand or the knuckle stance
  steady_time: 0.3      # released standing below a low branch: the legs hold still this long first
  lift_flex: 0.05       # released standing below a low branch: the legs extend (at most to this flex)
  lift_above: 0.082     #   until the grip points are this far above the branch axis: inside the
                        #   hook's passage, under the finger tip (0.065) and above the forearm's end
                        #   (0.09), whose corner catches the branch from below higher up
  lift_time: 0.3        #   over this time
  clear_above: 0.066    # once both grip points are this far above the axis (the finger tip clear)
  clear_ahead: 0.11     #   the hands move forward until they are this far ahead of the axis, out
  clear_time: 0.3       #   of the hook's passage, over this time, for the swing down in front
  servo_gain: 6.0       # hand servo (lift, clear) on the measured grip points: shoulder pitch rate
  servo_rate: 0.8       #   per error [1/s], at most this [rad/s]
  com_gain: 3.0         # standing after the release, ankle strategy: ankle pitch [rad] per metre of
  com_damping: 0.5      #   COM ahead of the soles' centre, and per m/s of its rate
  trunk_gain: 1.0       # hip strategy: hip pitch [rad] per rad of trunk pitch,
  trunk_damping: 0.1    #   and per rad/s of its rate
  hip_com_gain: 4.0     # hip strategy: hip pitch [rad] per metre of COM offset (flexed when behind)
  balance_ramp: 0.2     # both ramped in over this time from the release
  ankle_feedforward: 1.0 # standing: share of the weight's moment about the ankles fed forward
  ankle_damping: 6.0    # standing: ankle torque against the trunk's pitch rate [N m s/rad]
  gimbal_zone: 0.9      # as in ground_to_hang
  gimbal_gain: 0.25
  still_speed: 0.08     # statically stable: COM speed below this
  still_rate: 0.3       # ... and trunk rate below this
  still_time: 0.5       # ... for this long, both soles (and knuckles for quadruped) on the ground
  support_margin: 0.03  # ... and the COM within this of the hull of the contacts' centres of pressure
  place_after: 0.2      # hang_to_quadruped: the stand still this long, then biped_to_quadruped places
                        #   the knuckles (its own phases and end test)
  timeout: 3.5          # fail (timeout) when not stable (the stand; the quadruped: still) by then
                        #   (not counting the brace below)
  brace_min_time: 0.3   # one hand holding at touchdown (after a brachiation's last catch): the hand
  brace_time: 2.0       #   keeps holding, the legs stop where they are, the balance acts; at least
  brace_speed: 0.1      #   brace_min_time, then until statically stable (COM within support_margin,
  brace_rate: 0.3       #   slower than brace_speed, trunk slower than brace_rate), at most brace_time
                        #   (or until the hook has lost the branch)
  brace_leg_gain: 0.05  # the touchdown of a one-hand hang: the legs' sagittal PD gains scaled to this
  brace_leg_ramp: 0.05  #   (in over brace_leg_ramp [s]) for brace_min_time, back over another: the legs
                        #   give; stiff, the swinging body's stop pushed the hand out of its hook
  wait_time: 3.0        # one hand holding (a brachiation's last catch), still swinging: the free arm
                        #   folds down to the front (forward_time), then the reach waits at most this
                        #   long for the swing to turn behind the holding hook:
  turn_speed: 0.2       #   the COM behind it, moving towards the landing side slower than this [m/s]
  still_amplitude: 0.03 #   or at once when the swing's amplitude about the hook is below this [m]
  side_com_gain: 3.0    # the one-hand way down, standing (brace and after): the balance across the
  side_com_damping: 0.5 #   trunk too (a side-hand swing lands sideways): ankle roll [rad] per metre
  side_trunk_gain: 1.0  #   of COM offset to the side of the soles' centre and per m/s of its rate;
  side_trunk_damping: 0.1 # hip roll [rad] per rad of trunk roll and per rad/s of its rate
  face_landing: 1.0     # the one-hand wait: share of the turn (the holding shoulder's yaw) that faces
                        #   the trunk along the landing direction (the swing then sagittal)
