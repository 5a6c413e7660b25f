<?xml version="1.0"?>
<!--
  Universal Robots UR5 (CB3), written for idlab from the same parameters as ur5.json:
  Universal Robots' published DH table, masses and centres of mass ("DH parameters for
  calculations of kinematics and dynamics"; d1 = 0.089159, a2 = -0.425, a3 = -0.39225,
  d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m), and the cylinder-approximation inertia tensors of
  Universal Robots' ROS 2 description (config/ur5/physical_parameters.yaml).
  The link frames sit at the joints in the layout of the ROS descriptions (the shoulder offset
  0.13585 m and elbow offset 0.1197 m, axes along y and z), not in DH frames; q = 0 is the DH
  zero pose, each joint turning the way its DH joint does, so that idlab's conversion gives the
  same M(q), C(q, qd) and phi(q) as ur5.json. Each inertial's rpy turns its link frame into the
  DH frame, in which the published centre of mass and tensor are given. The base's mass (ROS's
  4 kg) does not move and so does not count.
-->
<robot name="ur5">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.00443333156" ixy="0" ixz="0" iyy="0.00443333156" iyz="0" izz="0.0072"/>
    </inertial>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 -0.02561" rpy="1.5707963267948966 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.014972358333333331" ixy="0" ixz="0" iyy="0.01040625" iyz="0" izz="0.014972358333333331"/>
    </inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 -0.13585 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 -0.02249" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.0151074" ixy="0" ixz="0" iyy="0.13388583541666665" iyz="0" izz="0.13388583541666665"/>
    </inertial>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 -0.1197" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.24225 0 0.01035" rpy="0 0 0"/>
      <mass value="2.33"/>
      <inertia ixx="0.004095" ixy="0" ixz="0" iyy="0.031216803515624995" iyz="0" izz="0.031216803515624995"/>
    </inertial>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.0912 -0.01634" rpy="3.141592653589793 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.002013889583333333" ixy="0" ixz="0" iyy="0.0021942" iyz="0" izz="0.002013889583333333"/>
    </inertial>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 -0.01634 -0.09285" rpy="1.5707963267948966 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0018310395833333333" ixy="0" ixz="0" iyy="0.0021942" iyz="0" izz="0.0018310395833333333"/>
    </inertial>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 -0.09465" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 -0.081141 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="8.062475833333332e-05" ixy="0" ixz="0" iyy="8.062475833333332e-05" iyz="0" izz="0.0001321171875"/>
    </inertial>
  </link>
  <joint name="tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 -0.0823 0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
