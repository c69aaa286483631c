# Tunables of the ground transitions (locomotion/transitions/*.hpp; docs/transitions.md). Times [s],
# lengths [m], angles [rad], speeds [m/s], rates [rad/s]. Every posture is computed from the model
# (limb lengths, COM, contact points, the knuckle stance of knuckle_stance.hpp); these only shape
# the motion between them.
transitions:
  rate_budget: 0.8          # a phase lasts at least so long that no joint's planned rate exceeds
                            #   this share of its URDF velocity limit (smooth cubic, 1.5x mean rate)
  settle:                   # success: the end posture held statically this long
    time: 0.5
    max_com_speed: 0.05     # COM speed at most
    max_joint_rate: 0.5     # every joint's rate at most
    support_margin: 0.02    # COM ground point at most this far outside the contacts' hull
    timeout: 1.5            # after the last phase, at most this long to settle
  biped_to_quadruped:
    lean_time: 1.0          # lean forward, flex the legs and put the knuckles down
    arm_lead: 0.35          # the arms finish this share of the lean before the legs
    reach_below: 0.03       # the knuckles aim this far below the ground while they reach
    step_time: 0.4          # each sole steps out to the stance's width (four-point support)
    step_height: 0.03       # lift of a stepping sole
    max_tilt: 1.2           # trunk tilt at which the transition has fallen
  quadruped_to_biped:
    step_shift: 0.04        # the trunk moves this far forward over the knuckles while the soles step
    step_time: 0.4          # each sole steps in under its hip (four-point support)
    step_height: 0.03
    shift_time: 0.7         # hips back and down until the COM is over the soles
    crouch_extension: 0.7   # hip-to-ankle distance / leg length in the crouch
    rise_time: 0.7          # push up to the standing posture
    ankle_gain_scale: 0.5   # on the ankles' PD gains while rising and settling (the soles settle flat)
    balance_gain: 1.0       # ankle strategy while rising and settling: ankle pitch per metre of COM
    balance_damping: 0.3    #   error over the middle of the soles, and per m/s of COM speed
    max_tilt: 1.2
  get_up:
    push_time: 1.2          # prone: the arms push the chest up
    push_pitch: 1.1         # to this trunk pitch from vertical, the legs lying behind
    hip_height: 0.06        # root above the ground while the legs lie
    hand_ahead: 0.1         # knuckles this far ahead of the shoulders
    reach_below: 0.03       # and aimed this far under the ground
    tuck_time: 1.5          # the legs fold under the body
    tuck_pitch: 2.2         # with the trunk this far from vertical (the hips up on the folded legs)
    tuck_extension: 0.8     # legs folded to this hip-to-ankle distance / leg length
    stance_time: 2.0        # into the knuckle stance
    roll_time: 1.0          # supine: the roll onto the right side and over onto the front (the push
                            #   waits until the face is down): each of its plant and push phases
    overhead: 2.9           # the right arm's shoulder pitch overhead while rolling
    plant_hip: 1.0          # plant: the left sole on the ground beside the right knee (hip flexion,
    plant_knee: 2.0         #   knee flexion; the ankle at its stop), the right toes pointed
    far_hip: 0.3            #   and the right hip extended this much, so neither right limb props the roll
    push_hip: 0.2           # push: the left leg extends to this hip extension and knee flexion, its hip
    push_knee: 1.0          #   roll at the inner stop, the left arm pressing down behind: onto the side
    over_time: 0.6          # over: the left arm forward (elbow over_elbow), the left leg straight
    over_elbow: 0.2
    release_time: 0.8       # release: the left elbow folds and the arm turns out, so it does not prop
    release_elbow: 1.8      #   the chest and the body falls onto its front
    release_yaw: 0.3
    front_angle: 0.6        # the body's turn about its long axis from face down (the trunk's attitude at
                            #   the start): up to this it pushes up at once; beyond it rolls first
    face_down_angle: 0.8    # after a roll the push waits until the turn from face down is below this
    back_angle: 1.9         # from this turn on it lies on its back (the whole roll: plant, push, over,
                            #   release); between front_angle and this on a side (side_over, release),
                            #   rolling towards the side that is down (mirrored for the left)
    half_angle: 1.3         # below this turn a side lies half-way to the front: the upper arm stays along
                            #   the body (held forward it would reach into the ground and prop the body)
    side_time: 1.0          # side_over: the upper arm and leg forward, the lower arm overhead
    standing_tilt: 1.2      # still standing (both soles and a knuckle down, the trunk's long axis at most
                            #   this far from vertical; lying it is ~pi/2): only the stance phase
    gain_scale: 1.0         # on the PD gains while getting up
    attempts: 3             # in all: after one that fails (the push waits for a face that is not down,
                            #   the stance does not settle) the next is planned from how the body lies
                            #   then (a roll that went past the front onto the back, a somersault)
