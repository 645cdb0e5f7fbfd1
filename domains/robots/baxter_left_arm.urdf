<?xml version="1.0"?>
<!-- A Baxter-like left arm with a parallel gripper, for faber's simulator.
     Written for faber from the published kinematic figures of Rethink Robotics'
     baxter_description (BSD): joint origins, axes, limits, efforts and velocities,
     collision cylinders and link masses as listed in the robot's description.
     Primitive shapes only. The root link `base` is the arm mount (the frame
     s0 is measured from); a scene places it with `robot "..." at (x, y, z) yaw D`.
     The gripper is faber's own: a palm and two prismatic box fingers closing
     along the hand's y axis, 0 to 0.04 m each (open, the inner faces are
     0.08 m apart). The tool point is 0.10 m along the hand's z axis. -->
<robot name="baxter_left_arm">
  <link name="base">
    <inertial><origin xyz="0 0 -0.05"/><mass value="5.0"/><inertia ixx="0.020833" ixy="0" ixz="0" iyy="0.020833" iyz="0" izz="0.033333"/></inertial>
    <visual><origin xyz="0 0 -0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></visual>
    <collision><origin xyz="0 0 -0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <link name="upper_shoulder">
    <inertial><origin xyz="0 0 0.1361"/><mass value="5.7"/><inertia ixx="0.040324" ixy="0" ixz="0" iyy="0.040324" iyz="0" izz="0.010260"/></inertial>
    <visual><origin xyz="0 0 0.1361"/><geometry><cylinder radius="0.06" length="0.2722"/></geometry></visual>
    <collision><origin xyz="0 0 0.1361"/><geometry><cylinder radius="0.06" length="0.2722"/></geometry></collision>
  </link>
  <link name="lower_shoulder">
    <inertial><origin xyz="0 0 0"/><mass value="3.23"/><inertia ixx="0.006783" ixy="0" ixz="0" iyy="0.006783" iyz="0" izz="0.005814"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>
  <link name="upper_elbow">
    <inertial><origin xyz="0 0 0.08"/><mass value="4.31"/><inertia ixx="0.055743" ixy="0" ixz="0" iyy="0.055743" iyz="0" izz="0.007758"/></inertial>
    <visual><origin xyz="0 0 -0.0535"/><geometry><cylinder radius="0.06" length="0.107"/></geometry></visual>
    <collision><origin xyz="0 0 -0.0535"/><geometry><cylinder radius="0.06" length="0.107"/></geometry></collision>
    <visual><origin xyz="0 0 0.1365"/><geometry><cylinder radius="0.06" length="0.273"/></geometry></visual>
    <collision><origin xyz="0 0 0.1365"/><geometry><cylinder radius="0.06" length="0.273"/></geometry></collision>
  </link>
  <link name="lower_elbow">
    <inertial><origin xyz="0 0 0"/><mass value="2.07"/><inertia ixx="0.003588" ixy="0" ixz="0" iyy="0.003588" iyz="0" izz="0.003726"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
  </link>
  <link name="upper_forearm">
    <inertial><origin xyz="0 0 0.09"/><mass value="2.25"/><inertia ixx="0.026325" ixy="0" ixz="0" iyy="0.026325" iyz="0" izz="0.004050"/></inertial>
    <visual><origin xyz="0 0 -0.044"/><geometry><cylinder radius="0.06" length="0.088"/></geometry></visual>
    <collision><origin xyz="0 0 -0.044"/><geometry><cylinder radius="0.06" length="0.088"/></geometry></collision>
    <visual><origin xyz="0 0 0.136"/><geometry><cylinder radius="0.06" length="0.272"/></geometry></visual>
    <collision><origin xyz="0 0 0.136"/><geometry><cylinder radius="0.06" length="0.272"/></geometry></collision>
  </link>
  <link name="lower_forearm">
    <inertial><origin xyz="0 0 0"/><mass value="1.61"/><inertia ixx="0.002791" ixy="0" ixz="0" iyy="0.002791" iyz="0" izz="0.002898"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
  </link>
  <link name="wrist">
    <inertial><origin xyz="0 0 0"/><mass value="0.35"/><inertia ixx="0.001109" ixy="0" ixz="0" iyy="0.001109" iyz="0" izz="0.000630"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.165"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.165"/></geometry></collision>
  </link>
  <link name="hand">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.49"/><inertia ixx="0.000604" ixy="0" ixz="0" iyy="0.000604" iyz="0" izz="0.000392"/></inertial>
    <visual><origin xyz="0 0 -0.0232"/><geometry><cylinder radius="0.04" length="0.0464"/></geometry></visual>
    <collision><origin xyz="0 0 -0.0232"/><geometry><cylinder radius="0.04" length="0.0464"/></geometry></collision>
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.04 0.11 0.05"/></geometry></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.04 0.11 0.05"/></geometry></collision>
  </link>
  <link name="finger_left">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="0.000015" ixy="0" ixz="0" iyy="0.000017" iyz="0" izz="0.000002"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.02 0.01 0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.02 0.01 0.06"/></geometry></collision>
  </link>
  <link name="finger_right">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="0.000015" ixy="0" ixz="0" iyy="0.000017" iyz="0" izz="0.000002"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.02 0.01 0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.02 0.01 0.06"/></geometry></collision>
  </link>
  <joint name="s0" type="revolute">
    <parent link="base"/><child link="upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70168" upper="1.70168" velocity="2.5" effort="60"/>
  </joint>
  <joint name="s1" type="revolute">
    <parent link="upper_shoulder"/><child link="lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.570796 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" velocity="2.5" effort="60"/>
  </joint>
  <joint name="e0" type="revolute">
    <parent link="lower_shoulder"/><child link="upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.570796 0 1.570796"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05418" upper="3.05418" velocity="2.5" effort="60"/>
  </joint>
  <joint name="e1" type="revolute">
    <parent link="upper_elbow"/><child link="lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.570796 -1.570796 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" velocity="2.5" effort="60"/>
  </joint>
  <joint name="w0" type="revolute">
    <parent link="lower_elbow"/><child link="upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.570796 0 1.570796"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="5.0" effort="20"/>
  </joint>
  <joint name="w1" type="revolute">
    <parent link="upper_forearm"/><child link="lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.570796 -1.570796 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="2.094" velocity="5.0" effort="20"/>
  </joint>
  <joint name="w2" type="revolute">
    <parent link="lower_forearm"/><child link="wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.570796 0 1.570796"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="5.0" effort="20"/>
  </joint>
  <joint name="hand_fixed" type="fixed">
    <parent link="wrist"/><child link="hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="hand"/><child link="finger_left"/>
    <origin xyz="0 0.045 0.08" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" velocity="0.2" effort="50"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="hand"/><child link="finger_right"/>
    <origin xyz="0 -0.045 0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.2" effort="50"/>
  </joint>
</robot>
