<?xml version="1.0"?>
<!-- Gorilla Robot II model for mloco: 1.0 m standing, 20.0 kg, 20 actuated revolute joints.
     Documented in robots/gorilla2/README.md (frames, sign conventions, tables). Inertias are the
     solid-body inertias of the collision shapes with the link mass split by volume. -->
<robot name="gorilla2">
  <material name="body"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="limb"><color rgba="0.45 0.45 0.5 1"/></material>
  <material name="contact"><color rgba="0.8 0.5 0.2 1"/></material>
  <!-- trunk: frame at the pelvis centre, 0.45 m above the soles at q = 0 -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.18" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.141167" ixy="0" ixz="0" iyy="0.127867" iyz="0" izz="0.0431667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.18" rpy="0 0 0"/>
      <geometry><box size="0.16 0.22 0.44"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <!-- The trunk's shell stops above the hip joints (z = -0.02) and the thighs' upper ends
           (0.05 m from them), so the legs flex through their whole range. -->
      <origin xyz="0 0 0.2225" rpy="0 0 0"/>
      <geometry><box size="0.16 0.22 0.355"/></geometry>
    </collision>
  </link>
  <joint name="head_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="head"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.02 0 0.075" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00328333" ixy="0" ixz="0" iyy="0.00350833" iyz="0" izz="0.00304167"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.14 0.13 0.15"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.14 0.13 0.15"/></geometry>
    </collision>
  </link>
  <!-- left arm -->
  <joint name="l_shoulder_yaw_joint" type="revolute">
    <parent link="base_link"/>
    <child link="l_shoulder_yaw_link"/>
    <origin xyz="0 0.155 0.37" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="40" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000114375" ixy="0" ixz="0" iyy="0.000114375" iyz="0" izz="0.00018375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.03"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_pitch_joint" type="revolute">
    <parent link="l_shoulder_yaw_link"/>
    <child link="l_shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.4" upper="1" effort="90" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_shoulder_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="7.2e-05" ixy="0" ixz="0" iyy="7.2e-05" iyz="0" izz="7.2e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_roll_joint" type="revolute">
    <parent link="l_shoulder_link"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="2.4" effort="90" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0061275" ixy="0" ixz="0" iyy="0.0061275" iyz="0" izz="0.000735"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.24"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.24"/></geometry>
    </collision>
  </link>
  <joint name="l_elbow_joint" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_forearm"/>
    <origin xyz="0 0 -0.32" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.6" effort="70" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_forearm">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00340667" ixy="0" ixz="0" iyy="0.00340667" iyz="0" izz="0.00036"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="l_wrist_fixed_joint" type="fixed">
    <parent link="l_forearm"/>
    <child link="l_hand"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
  </joint>
  <!-- palm plate behind the grip point, knuckle pad below it (knuckle-walking contact) -->
  <link name="l_hand">
    <inertial>
      <origin xyz="-0.0203125 0 -0.0834375" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000559268" ixy="0" ixz="0.000142822" iyy="0.000554551" iyz="0" izz="0.000240283"/>
    </inertial>
    <visual>
      <origin xyz="-0.0325 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.025 0.07 0.1"/></geometry>
      <material name="contact"/>
    </visual>
    <collision>
      <origin xyz="-0.0325 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.025 0.07 0.1"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.1225" rpy="0 0 0"/>
      <geometry><box size="0.06 0.07 0.025"/></geometry>
      <material name="contact"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1225" rpy="0 0 0"/>
      <geometry><box size="0.06 0.07 0.025"/></geometry>
    </collision>
  </link>
  <joint name="l_gripper_fixed_joint" type="fixed">
    <parent link="l_hand"/>
    <child link="l_gripper"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <!-- grip point: a gripped branch lies along this frame's y axis -->
  <link name="l_gripper">
  </link>
  <joint name="l_gripper_joint" type="revolute">
    <parent link="l_hand"/>
    <child link="l_gripper_finger"/>
    <origin xyz="0.035 0 -0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.2" effort="10" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_gripper_finger">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="7.08333e-05" ixy="0" ixz="0" iyy="4.27083e-05" iyz="0" izz="3.1875e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.015 0.06 0.07"/></geometry>
      <material name="contact"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.015 0.06 0.07"/></geometry>
    </collision>
  </link>
  <!-- right arm -->
  <joint name="r_shoulder_yaw_joint" type="revolute">
    <parent link="base_link"/>
    <child link="r_shoulder_yaw_link"/>
    <origin xyz="0 -0.155 0.37" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="40" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000114375" ixy="0" ixz="0" iyy="0.000114375" iyz="0" izz="0.00018375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.03"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_pitch_joint" type="revolute">
    <parent link="r_shoulder_yaw_link"/>
    <child link="r_shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.4" upper="1" effort="90" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_shoulder_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="7.2e-05" ixy="0" ixz="0" iyy="7.2e-05" iyz="0" izz="7.2e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_roll_joint" type="revolute">
    <parent link="r_shoulder_link"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.4" upper="0.6" effort="90" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0061275" ixy="0" ixz="0" iyy="0.0061275" iyz="0" izz="0.000735"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.24"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.24"/></geometry>
    </collision>
  </link>
  <joint name="r_elbow_joint" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 0 -0.32" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.6" effort="70" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_forearm">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00340667" ixy="0" ixz="0" iyy="0.00340667" iyz="0" izz="0.00036"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="r_wrist_fixed_joint" type="fixed">
    <parent link="r_forearm"/>
    <child link="r_hand"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
  </joint>
  <!-- palm plate behind the grip point, knuckle pad below it (knuckle-walking contact) -->
  <link name="r_hand">
    <inertial>
      <origin xyz="-0.0203125 0 -0.0834375" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000559268" ixy="0" ixz="0.000142822" iyy="0.000554551" iyz="0" izz="0.000240283"/>
    </inertial>
    <visual>
      <origin xyz="-0.0325 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.025 0.07 0.1"/></geometry>
      <material name="contact"/>
    </visual>
    <collision>
      <origin xyz="-0.0325 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.025 0.07 0.1"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.1225" rpy="0 0 0"/>
      <geometry><box size="0.06 0.07 0.025"/></geometry>
      <material name="contact"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1225" rpy="0 0 0"/>
      <geometry><box size="0.06 0.07 0.025"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_fixed_joint" type="fixed">
    <parent link="r_hand"/>
    <child link="r_gripper"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <!-- grip point: a gripped branch lies along this frame's y axis -->
  <link name="r_gripper">
  </link>
  <joint name="r_gripper_joint" type="revolute">
    <parent link="r_hand"/>
    <child link="r_gripper_finger"/>
    <origin xyz="0.035 0 -0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.2" effort="10" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_gripper_finger">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="7.08333e-05" ixy="0" ixz="0" iyy="4.27083e-05" iyz="0" izz="3.1875e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.015 0.06 0.07"/></geometry>
      <material name="contact"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.015 0.06 0.07"/></geometry>
    </collision>
  </link>
  <!-- left leg -->
  <joint name="l_hip_roll_joint" type="revolute">
    <parent link="base_link"/>
    <child link="l_hip_link"/>
    <origin xyz="0 0.08 -0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.8" effort="80" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_hip_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000108" ixy="0" ixz="0" iyy="0.000108" iyz="0" izz="0.000108"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_pitch_joint" type="revolute">
    <parent link="l_hip_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="1" effort="80" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00264333" ixy="0" ixz="0" iyy="0.00264333" iyz="0" izz="0.00104"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.14"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="l_knee_joint" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.4" effort="80" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00193958" ixy="0" ixz="0" iyy="0.00193958" iyz="0" izz="0.0006125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.14"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="l_ankle_pitch_joint" type="revolute">
    <parent link="l_shank"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="50" velocity="7"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="5.33333e-05" ixy="0" ixz="0" iyy="5.33333e-05" iyz="0" izz="5.33333e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
    </collision>
  </link>
  <joint name="l_ankle_roll_joint" type="revolute">
    <parent link="l_ankle_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="50" velocity="7"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="l_foot">
    <inertial>
      <origin xyz="0.025 0 -0.0375" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000218125" ixy="0" ixz="0" iyy="0.000825625" iyz="0" izz="0.0010125"/>
    </inertial>
    <visual>
      <origin xyz="0.025 0 -0.0375" rpy="0 0 0"/>
      <geometry><box size="0.18 0.09 0.025"/></geometry>
      <material name="contact"/>
    </visual>
    <collision>
      <origin xyz="0.025 0 -0.0375" rpy="0 0 0"/>
      <geometry><box size="0.18 0.09 0.025"/></geometry>
    </collision>
  </link>
  <joint name="l_sole_fixed_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0.025 0 -0.05" rpy="0 0 0"/>
  </joint>
  <!-- sole centre: z up, origin on the sole surface -->
  <link name="l_sole">
  </link>
  <!-- right leg -->
  <joint name="r_hip_roll_joint" type="revolute">
    <parent link="base_link"/>
    <child link="r_hip_link"/>
    <origin xyz="0 -0.08 -0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.4" effort="80" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_hip_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000108" ixy="0" ixz="0" iyy="0.000108" iyz="0" izz="0.000108"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_pitch_joint" type="revolute">
    <parent link="r_hip_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="1" effort="80" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00264333" ixy="0" ixz="0" iyy="0.00264333" iyz="0" izz="0.00104"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.14"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="r_knee_joint" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.4" effort="80" velocity="6"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00193958" ixy="0" ixz="0" iyy="0.00193958" iyz="0" izz="0.0006125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.14"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="r_ankle_pitch_joint" type="revolute">
    <parent link="r_shank"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="50" velocity="7"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="5.33333e-05" ixy="0" ixz="0" iyy="5.33333e-05" iyz="0" izz="5.33333e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
      <material name="limb"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
    </collision>
  </link>
  <joint name="r_ankle_roll_joint" type="revolute">
    <parent link="r_ankle_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="50" velocity="7"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="r_foot">
    <inertial>
      <origin xyz="0.025 0 -0.0375" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000218125" ixy="0" ixz="0" iyy="0.000825625" iyz="0" izz="0.0010125"/>
    </inertial>
    <visual>
      <origin xyz="0.025 0 -0.0375" rpy="0 0 0"/>
      <geometry><box size="0.18 0.09 0.025"/></geometry>
      <material name="contact"/>
    </visual>
    <collision>
      <origin xyz="0.025 0 -0.0375" rpy="0 0 0"/>
      <geometry><box size="0.18 0.09 0.025"/></geometry>
    </collision>
  </link>
  <joint name="r_sole_fixed_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0.025 0 -0.05" rpy="0 0 0"/>
  </joint>
  <!-- sole centre: z up, origin on the sole surface -->
  <link name="r_sole">
  </link>
</robot>
