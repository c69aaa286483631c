# Semantics of gorilla2.urdf (after SRDF): what its links and joints are for. Read with the URDF
# (robots/robot_semantics.hpp); every name must exist in the model. Format: robots/gorilla2/README.md.
robot: gorilla2

# Limbs: the joints a locomotion mode addresses by role, per side.
limbs:
  left_arm:
    side: left
    joints: {shoulder_yaw: l_shoulder_yaw_joint, shoulder_pitch: l_shoulder_pitch_joint,
             shoulder_roll: l_shoulder_roll_joint, elbow: l_elbow_joint, gripper: l_gripper_joint}
  right_arm:
    side: right
    joints: {shoulder_yaw: r_shoulder_yaw_joint, shoulder_pitch: r_shoulder_pitch_joint,
             shoulder_roll: r_shoulder_roll_joint, elbow: r_elbow_joint, gripper: r_gripper_joint}
  left_leg:
    side: left
    joints: {hip_roll: l_hip_roll_joint, hip_pitch: l_hip_pitch_joint, knee: l_knee_joint,
             ankle_pitch: l_ankle_pitch_joint, ankle_roll: l_ankle_roll_joint}
  right_leg:
    side: right
    joints: {hip_roll: r_hip_roll_joint, hip_pitch: r_hip_pitch_joint, knee: r_knee_joint,
             ankle_pitch: r_ankle_pitch_joint, ankle_roll: r_ankle_roll_joint}

# End effectors: a hook holds branches at its grip point (`link`); a knuckle pad and a sole bear
# the robot on the ground. `contact_links` are the links whose contacts each one senses.
end_effectors:
  - {name: l_hook, kind: hook, side: left, link: l_gripper, finger_link: l_gripper_finger,
     contact_links: [l_forearm, l_hand, l_gripper_finger]}
  - {name: r_hook, kind: hook, side: right, link: r_gripper, finger_link: r_gripper_finger,
     contact_links: [r_forearm, r_hand, r_gripper_finger]}
  - {name: l_knuckle, kind: knuckle, side: left, link: l_hand, contact_links: [l_hand]}
  - {name: r_knuckle, kind: knuckle, side: right, link: r_hand, contact_links: [r_hand]}
  - {name: l_sole, kind: sole, side: left, link: l_sole, contact_links: [l_ankle_link, l_foot]}
  - {name: r_sole, kind: sole, side: right, link: r_sole, contact_links: [r_ankle_link, r_foot]}

# Motors as the joints see them: the reflected inertia of each geared motor (gear ratio squared
# times the rotor's inertia) [kg m^2]. Assumed, not measured on the robot: geared servo motors of
# these torque classes (ratios of about 100-150 on rotors of about 1e-6 kg m^2); a joint not
# listed has none. docs/brachiation.md shows how the results depend on them.
motors:
  - {joints: [l_shoulder_pitch_joint, r_shoulder_pitch_joint, l_shoulder_roll_joint, r_shoulder_roll_joint],
     reflected_inertia: 0.02}
  - {joints: [l_hip_roll_joint, r_hip_roll_joint, l_hip_pitch_joint, r_hip_pitch_joint, l_knee_joint,
              r_knee_joint], reflected_inertia: 0.02}
  - {joints: [l_elbow_joint, r_elbow_joint], reflected_inertia: 0.015}
  - {joints: [l_shoulder_yaw_joint, r_shoulder_yaw_joint, l_ankle_pitch_joint, r_ankle_pitch_joint,
              l_ankle_roll_joint, r_ankle_roll_joint], reflected_inertia: 0.01}
  - {joints: [l_gripper_joint, r_gripper_joint], reflected_inertia: 0.001}

# Named postures: the joints each sets [rad]; the others keep the value they are applied to.
# stand is q = 0; hang_left/hang_right put that arm straight overhead (shoulder pitch -pi).
postures:
  stand: {}
  hang_left: {l_shoulder_pitch_joint: -3.141592653589793}
  hang_right: {r_shoulder_pitch_joint: -3.141592653589793}
  # The quadruped's knuckle stance, as locomotion/quadruped/knuckle_stance.hpp computes it from the
  # limb lengths (tests/locomotion/quadruped_test.cpp checks the two agree); the start of `mloco walk`.
  knuckle_stance: {l_hip_roll_joint: 0.1977, l_hip_pitch_joint: -0.8792, l_knee_joint: 0.9780,
                   l_ankle_pitch_joint: -0.6328, l_ankle_roll_joint: -0.1977,
                   l_shoulder_yaw_joint: 0.0, l_shoulder_pitch_joint: -0.4469,
                   l_shoulder_roll_joint: 0.0570, l_elbow_joint: 0.4000, l_gripper_joint: 1.1500,
                   r_hip_roll_joint: -0.1977, r_hip_pitch_joint: -0.8792, r_knee_joint: 0.9780,
                   r_ankle_pitch_joint: -0.6328, r_ankle_roll_joint: 0.1977, r_shoulder_yaw_joint: 0.0,
                   r_shoulder_pitch_joint: -0.4469, r_shoulder_roll_joint: -0.0570,
                   r_elbow_joint: 0.4000, r_gripper_joint: 1.1500}

# The tracker (paper Fig. 13): a marker at each link's origin, in this order; `role` (hand, elbow,
# shoulder, neck, pelvis, ankle) and `side` say what a measurement uses it for.
tracker:
  markers:
    - {name: l_hand, link: l_gripper, role: hand, side: left}
    - {name: r_hand, link: r_gripper, role: hand, side: right}
    - {name: l_elbow, link: l_forearm, role: elbow, side: left}
    - {name: r_elbow, link: r_forearm, role: elbow, side: right}
    - {name: l_shoulder, link: l_shoulder_link, role: shoulder, side: left}
    - {name: r_shoulder, link: r_shoulder_link, role: shoulder, side: right}
    - {name: neck, link: head, role: neck}
    - {name: pelvis, link: base_link, role: pelvis}
    - {name: l_ankle, link: l_ankle_link, role: ankle, side: left}
    - {name: r_ankle, link: r_ankle_link, role: ankle, side: right}
  # The COG estimate from the markers: segment midpoints weighed by nominal mass fractions
  # (trunk + head 0.40, each upper arm 0.085, each forearm + hand 0.06, each leg 0.155).
  cog:
    - {fraction: 0.40, segments: [[neck, pelvis]]}
    - {fraction: 0.085, segments: [[l_shoulder, l_elbow], [r_shoulder, r_elbow]]}
    - {fraction: 0.06, segments: [[l_elbow, l_hand], [r_elbow, r_hand]]}
    - {fraction: 0.155, segments: [[pelvis, l_ankle], [pelvis, r_ankle]]}
