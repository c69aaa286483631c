#Tunables of brachiation(locomotion / brachiation / brachiation_params.hpp; docs / brachiation.md) : the
#swing, the designed locomotion primitives of both styles, the gripper logic, the learned
#coefficients, and the learner's defaults. The one source of defaults for the library, `mloco
#brachiate` and the tests; `mloco brachiate-- params FILE` overrides any of these keys.
#Angles[rad], times[s], lengths[m], forces[N].

swing:
  period: 2.0               # primitive period of one leg-swing cycle (the pendulum's)
  hip_amplitude: 1.2        # hip pitch amplitude at the swing frequency
  hip_phase: 0.0            # its phase after the back extreme
  hip_lift: 0.0             # extra hip flexion at the bottoms (twice the frequency)
  knee_amplitude: 0.0       # knee flexion at the bottoms (twice the frequency)
  approach_rate: 0.3        # from the handed-over posture to the swing's first one, at this share of the rate limits
#Below a low branch the knees stay bent just enough for the body to clear the ground
#(leg_clearance.hpp) and the hips pump about a flexed centre.
  clearance_margin: 0.05    # [m] kept between the body and the support below it
  clearance_swing: 0.8      # [rad] either side of hanging still, as far as the swing goes
  tucked_hip_center: -1.0
  tucked_hip_amplitude: 0.9
  knots: 12                 # spline knots per cycle
  required_amplitude: 0.7   # back-extreme swing angle that starts locomotion
  secondary_required: 0.7   # the same for the secondary swing (one hand)
  max_cycles: 14            # swing cycles before giving up
  extreme_spacing: 0.6      # back extremes at least this fraction of a period apart
  extreme_threshold: 0.03   # and at least this far behind the vertical
  arm_return_time: 0.8      # arms back to the hanging posture after a catch
  arm_return: {shoulder_pitch: -3.141592653589793, shoulder_roll: 0.0, elbow: 0.0}

grasp:
  catch_force: 15.0         # |grasp force| on the free hand that confirms a catch
  confirm_time: 0.02        # the force must last this long
  confirm_timeout: 0.5      # a catch the force sensor does not confirm in this time fails
  arm_clearance: 0.08       # arm the free gripper once this far from the branches it left
  give_up_after: 0.6        # no catch this long after the locomotion window: a miss
  # The open fingers are pressed against their open stop by this share of their effort
  # limit: the palm striking a branch stops the hand within a step, and a finger resting just off
  # its stop swings on relative to it (4.1x its velocity limit over-hand); pressed there (ODE's
  # stop acts only once the joint is at it) it moves with the hand: at 0.3 (3 N m) no finger
  # exceeds its limit in `mloco brachiate`. Costs: over-hand catches that two tests measure moved
  # (the 6 variations 5 -> 4, the folded gap 2 lost; docs/brachiation.md, "The hooks' fingers").
  finger_preload: 0.3
  # A free finger that is not open when its locomotion starts (ground_to_hang hands over both
  # closed on the branch) opens from the window's start at most at this share of its rate limit.
  # On: a closed finger lies across the hook's opening and the grasp test follows the finger
  # (World::encloses), so a hook that reached closed could not catch (docs/brachiation.md).
  open_free_finger: true
  finger_open_rate: 0.9

#The locomotion coordinator of each style : behaviours and their primitives(eq.1 - 3).A
#primitive drives one joint role on `side` (support, free, or both = left and right), through
#knots at fractions `at` of the window with `value`s("from" = the desired position when the
#coordinator starts). `mirror : support | free` multiplies the values by + 1 when that side is the
#left one and -1 when it is the right one(yaw and roll are mirrored between the sides).
overhand:
  duration: 1.2
  free_hook_clearance: -1.0 # straight (folded at 0.06 the ditch's gap 2 was not learned, seed 1)
  continue_at_catch: 0.0    # off (0.22-0.31 rad behind at the catches; gap 2 not learned in 88 trials)
  behaviours:
    - name: leg_stretch     # legs swing forward and straighten: the COG moves toward the target
      primitives:
        - {side: both, joint: hip_pitch, at: [0, 0.45, 1], value: [from, -1.0, -0.6]}
        - {side: both, joint: knee, at: [0, 0.4, 1], value: [from, 0.1, 0.0]}
    - name: body_rotation_2  # the supporting arm's yaw turns the body about the hanging arm
      primitives:
        - {side: support, joint: shoulder_yaw, at: [0, 0.5, 1], value: [from, 0.15, 0.0], mirror: support}
    - name: body_lift       # the supporting arm pulls up near the bottom of the swing
      primitives:
        - {side: support, joint: elbow, at: [0, 0.45, 1], value: [from, 1.4, 0.9]}
        - {side: support, joint: shoulder_pitch, at: [0, 0.5, 1], value: [from, -3.0, -2.9]}
    - name: arm_reaching    # the free arm swings down, forward and up onto the target branch
      primitives:
        - {side: free, joint: shoulder_pitch, at: [0, 0.3, 0.65, 1], value: [from, -1.9, -2.3, -2.7]}
        - {side: free, joint: elbow, at: [0, 0.3, 0.7, 1], value: [from, 0.9, 0.2, 0.0]}
        - {side: free, joint: shoulder_roll, at: [0, 0.5, 1], value: [from, -0.3, -0.5], mirror: free}
#The closing reach : inverse kinematics of the free arm brings the branch into the hook
#(ReachServo in brachiation_params.hpp; docs / brachiation.md "Reaching into the hook").
  reach_servo:
    enabled: true
    start: 0.5              # window fraction from which it acts
    gain: 15.0              # [1/s]
    max_rate: 0.5           # of each joint's velocity limit
    clearance: 0.02         # [m] beyond the mouth while aligning across the hook
    engage: 0.2             # [m] only this close to the target branch
    max_offset: 0.8         # [rad]
    damping: 0.05           # [m]

sidehand:
  duration: 1.4
  # After a catch the arm that let go returns folded, its open hook straight below the branch the
  # other hand holds, this far below it; straight overhead it hung on that branch by contact
  # (-1: straight; docs/brachiation.md, "The free hand after a catch").
  free_hook_clearance: 0.06 # [m]
  # Continuous locomotion (issue 10 item 6): > 0 starts the next gap's locomotion at the catch's
  # confirmation when the body hangs at least this far behind the new branch [rad] (no secondary
  # swing). Off: at 0.3 (the default world's catches leave the body 0.41-0.47 behind side-hand)
  # the default world's gap 2 is learned (2 + 14 trials, 1.38 / 1.66 s catch to catch), but the
  # first seeded 10-branch ladder fell at gap 3 (82 trials; docs/brachiation.md, "Ten seeded branches").
  continue_at_catch: 0.0
  behaviours:
    - name: leg_stretch
      primitives:
        - {side: both, joint: hip_pitch, at: [0, 0.45, 1], value: [from, -1.0, -0.6]}
        - {side: both, joint: knee, at: [0, 0.4, 1], value: [from, 0.1, 0.0]}
    - name: body_rotation_2  # the body turns ~80 deg about the hanging arm; the free arm's yaw follows
      primitives:
        - {side: support, joint: shoulder_yaw, at: [0, 0.5, 1], value: [from, -1.36, -1.38], mirror: support}
        - {side: free, joint: shoulder_yaw, at: [0, 0.5, 1], value: [from, -1.36, -1.38], mirror: support}
    - name: body_lift
      primitives:
        - {side: support, joint: elbow, at: [0, 0.45, 1], value: [from, 1.4, 0.9]}
        - {side: support, joint: shoulder_pitch, at: [0, 0.5, 1], value: [from, -3.0, -2.9]}
    - name: arm_reaching    # the elbow clears the old branch, the arm tilts forward and back overhead
      primitives:
        - {side: free, joint: shoulder_pitch, at: [0, 0.36, 0.9, 1], value: [from, -2.63, -2.83, from]}
        - {side: free, joint: elbow, at: [0, 0.3, 0.65, 1], value: [from, 0.64, 0.2, 0.18]}
  reach_servo:
    enabled: false
    start: 0.5
    gain: 8.0
    max_rate: 0.5
    clearance: 0.01
    engage: 0.15
    max_offset: 0.8
    damping: 0.05

#The learned coefficients(r3, r4, r5, r6, t3, t4) : activations of four behaviours and the
#relative timing of two(a window shift of(tau - 1) x duration).
coefficients:
  - {name: r3 leg stretch, behaviour: leg_stretch, kind: activation}
  - {name: r4 body rotation 2, behaviour: body_rotation_2, kind: activation}
  - {name: r5 body lift, behaviour: body_lift, kind: activation}
  - {name: r6 arm reaching, behaviour: arm_reaching, kind: activation}
  - {name: t3 body lift timing, behaviour: body_lift, kind: timing}
  - {name: t4 arm reaching timing, behaviour: arm_reaching, kind: timing}

trial:
  settle: 0.4               # hold the last branch this long after letting go

#Error scales of the six indices(d_hand, x_hand, g_cog, theta_body, theta_shld, x_neck).
performance_scales: [0.05, 0.05, 0.05, 0.15, 0.15, 0.05]

learning:
  method: newton            # newton, fd (finite-difference descent) or es (evolution strategy)
  model: affine             # affine (finite-difference Jacobian) or paper (W = P R^-1)
  broyden: true             # rank-one updates between explorations
  backtrack: false          # reject steps that raise the error
  max_steps: 14             # learning steps per gap
  max_step: 0.3             # trust region per coefficient and step
  exploration: rotated      # coordinate (one coefficient per trial, the paper's) or rotated
  alpha: 0.2                # exploration step per trial (the paper's 0.05 explores coordinates)
  step_from_best: true      # step from the exploration's best trial when it beats the base
  trust_damping: false      # fit a long step into the trust region by damping, not by scaling
  return_to_best: false     # after a step that did not lower the error, explore at the point it left
  max_trials: 100           # trial budget of fd and es per gap
  lower: 0.2                # coefficient bounds
  upper: 2.5
  tolerance: 1.0e-6         # the learner's own guard; learning ends at the first catch
