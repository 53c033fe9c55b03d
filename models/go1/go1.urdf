<?xml version="1.0"?>
<!-- quad_drake Unitree Go1-class quadruped, primitive geometry. Every number and its source: README.md beside this file. -->
<robot name="go1" xmlns:drake="http://drake.mit.edu">
  <material name="trunk_grey"><color rgba="0.55 0.57 0.62 1"/></material>
  <material name="leg_dark"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="foot_black"><color rgba="0.05 0.05 0.05 1"/></material>
  <link name="base"/>
  <joint name="floating_base" type="fixed"><parent link="base"/><child link="trunk"/><origin xyz="0 0 0"/></joint>
  <link name="trunk">
    <inertial>
      <origin xyz="0.0223 0.002 -0.0005" rpy="-0.715765067 -1.56367408 -2.4208388"/>
      <mass value="5.204"/>
      <inertia ixx="0.0716565" ixy="0" ixz="0" iyy="0.0630105" iyz="0" izz="0.0168101"/>
    </inertial>
    <visual><geometry><box size="0.3762 0.0935 0.114"/></geometry><material name="trunk_grey"/></visual>
  </link>
  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed"><parent link="trunk"/><child link="imu_link"/><origin xyz="0 0 0"/></joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.0049166 -0.00762615 -8.865e-05" rpy="1.58964063 -0.00571985188 1.61434"/>
      <mass value="0.68"/>
      <inertia ixx="0.000734064" ixy="0" ixz="0" iyy="0.000468438" iyz="0" izz="0.000398719"/>
    </inertial>
    <visual><origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.08"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.00304722 -0.019315 -0.0305004" rpy="0.0821867018 -0.142657586 1.42154468"/>
      <mass value="1.009"/>
      <inertia ixx="0.00478717" ixy="0" ixz="0" iyy="0.00460903" iyz="0" izz="0.000709268"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.034 0.0245 0.213"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.00429862 0.000976676 -0.146197" rpy="0.0123288935 0.00190011236 1.61514249"/>
      <mass value="0.195862"/>
      <inertia ixx="0.00149767" ixy="0" ixz="0" iyy="0.00148468" iyz="0" izz="3.58427e-05"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><cylinder radius="0.01" length="0.213"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FL_foot">
    <visual><geometry><sphere radius="0.023"/></geometry><material name="foot_black"/></visual>
    <collision name="FL_foot_collision">
      <geometry><sphere radius="0.023"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="0.6"/>
        <drake:mu_static value="0.6"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="20.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <joint name="FL_hip_joint" type="revolute">
    <parent link="trunk"/><child link="FL_hip"/>
    <origin xyz="0.1881 0.04675 0"/><axis xyz="1 0 0"/>
    <dynamics damping="1.0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.863" upper="0.863"/>
  </joint>
  <joint name="FL_thigh_joint" type="revolute">
    <parent link="FL_hip"/><child link="FL_thigh"/>
    <origin xyz="0 0.08 0"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.686" upper="4.501"/>
  </joint>
  <joint name="FL_calf_joint" type="revolute">
    <parent link="FL_thigh"/><child link="FL_calf"/>
    <origin xyz="0 0 -0.213"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="35.55" velocity="20.06" lower="-2.818" upper="-0.888"/>
  </joint>
  <joint name="FL_foot_fixed" type="fixed"><parent link="FL_calf"/><child link="FL_foot"/><origin xyz="0 0 -0.213"/></joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.0049166 0.00762615 -8.865e-05" rpy="1.58964063 0.00571985188 1.52725266"/>
      <mass value="0.68"/>
      <inertia ixx="0.000734064" ixy="0" ixz="0" iyy="0.000468438" iyz="0" izz="0.000398719"/>
    </inertial>
    <visual><origin xyz="0 -0.04 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.08"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.00304722 0.019315 -0.0305004" rpy="0.0821867018 0.142657586 1.72004797"/>
      <mass value="1.009"/>
      <inertia ixx="0.00478717" ixy="0" ixz="0" iyy="0.00460903" iyz="0" izz="0.000709268"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.034 0.0245 0.213"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.00429862 0.000976676 -0.146197" rpy="0.0123288935 0.00190011236 1.61514249"/>
      <mass value="0.195862"/>
      <inertia ixx="0.00149767" ixy="0" ixz="0" iyy="0.00148468" iyz="0" izz="3.58427e-05"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><cylinder radius="0.01" length="0.213"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FR_foot">
    <visual><geometry><sphere radius="0.023"/></geometry><material name="foot_black"/></visual>
    <collision name="FR_foot_collision">
      <geometry><sphere radius="0.023"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="0.6"/>
        <drake:mu_static value="0.6"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="20.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <joint name="FR_hip_joint" type="revolute">
    <parent link="trunk"/><child link="FR_hip"/>
    <origin xyz="0.1881 -0.04675 0"/><axis xyz="1 0 0"/>
    <dynamics damping="1.0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.863" upper="0.863"/>
  </joint>
  <joint name="FR_thigh_joint" type="revolute">
    <parent link="FR_hip"/><child link="FR_thigh"/>
    <origin xyz="0 -0.08 0"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.686" upper="4.501"/>
  </joint>
  <joint name="FR_calf_joint" type="revolute">
    <parent link="FR_thigh"/><child link="FR_calf"/>
    <origin xyz="0 0 -0.213"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="35.55" velocity="20.06" lower="-2.818" upper="-0.888"/>
  </joint>
  <joint name="FR_foot_fixed" type="fixed"><parent link="FR_calf"/><child link="FR_foot"/><origin xyz="0 0 -0.213"/></joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.0049166 -0.00762615 -8.865e-05" rpy="1.55195202 -0.00571985188 1.52725266"/>
      <mass value="0.68"/>
      <inertia ixx="0.000734064" ixy="0" ixz="0" iyy="0.000468438" iyz="0" izz="0.000398719"/>
    </inertial>
    <visual><origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.08"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="-0.00304722 -0.019315 -0.0305004" rpy="0.0821867018 -0.142657586 1.42154468"/>
      <mass value="1.009"/>
      <inertia ixx="0.00478717" ixy="0" ixz="0" iyy="0.00460903" iyz="0" izz="0.000709268"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.034 0.0245 0.213"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0.00429862 0.000976676 -0.146197" rpy="0.0123288935 0.00190011236 1.61514249"/>
      <mass value="0.195862"/>
      <inertia ixx="0.00149767" ixy="0" ixz="0" iyy="0.00148468" iyz="0" izz="3.58427e-05"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><cylinder radius="0.01" length="0.213"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RL_foot">
    <visual><geometry><sphere radius="0.023"/></geometry><material name="foot_black"/></visual>
    <collision name="RL_foot_collision">
      <geometry><sphere radius="0.023"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="0.6"/>
        <drake:mu_static value="0.6"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="20.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <joint name="RL_hip_joint" type="revolute">
    <parent link="trunk"/><child link="RL_hip"/>
    <origin xyz="-0.1881 0.04675 0"/><axis xyz="1 0 0"/>
    <dynamics damping="1.0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.863" upper="0.863"/>
  </joint>
  <joint name="RL_thigh_joint" type="revolute">
    <parent link="RL_hip"/><child link="RL_thigh"/>
    <origin xyz="0 0.08 0"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.686" upper="4.501"/>
  </joint>
  <joint name="RL_calf_joint" type="revolute">
    <parent link="RL_thigh"/><child link="RL_calf"/>
    <origin xyz="0 0 -0.213"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="35.55" velocity="20.06" lower="-2.818" upper="-0.888"/>
  </joint>
  <joint name="RL_foot_fixed" type="fixed"><parent link="RL_calf"/><child link="RL_foot"/><origin xyz="0 0 -0.213"/></joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.0049166 0.00762615 -8.865e-05" rpy="1.55195202 0.00571985188 1.61434"/>
      <mass value="0.68"/>
      <inertia ixx="0.000734064" ixy="0" ixz="0" iyy="0.000468438" iyz="0" izz="0.000398719"/>
    </inertial>
    <visual><origin xyz="0 -0.04 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.08"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="-0.00304722 0.019315 -0.0305004" rpy="0.0821867018 0.142657586 1.72004797"/>
      <mass value="1.009"/>
      <inertia ixx="0.00478717" ixy="0" ixz="0" iyy="0.00460903" iyz="0" izz="0.000709268"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.034 0.0245 0.213"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0.00429862 0.000976676 -0.146197" rpy="0.0123288935 0.00190011236 1.61514249"/>
      <mass value="0.195862"/>
      <inertia ixx="0.00149767" ixy="0" ixz="0" iyy="0.00148468" iyz="0" izz="3.58427e-05"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><cylinder radius="0.01" length="0.213"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RR_foot">
    <visual><geometry><sphere radius="0.023"/></geometry><material name="foot_black"/></visual>
    <collision name="RR_foot_collision">
      <geometry><sphere radius="0.023"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="0.6"/>
        <drake:mu_static value="0.6"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="20.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <joint name="RR_hip_joint" type="revolute">
    <parent link="trunk"/><child link="RR_hip"/>
    <origin xyz="-0.1881 -0.04675 0"/><axis xyz="1 0 0"/>
    <dynamics damping="1.0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.863" upper="0.863"/>
  </joint>
  <joint name="RR_thigh_joint" type="revolute">
    <parent link="RR_hip"/><child link="RR_thigh"/>
    <origin xyz="0 -0.08 0"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.686" upper="4.501"/>
  </joint>
  <joint name="RR_calf_joint" type="revolute">
    <parent link="RR_thigh"/><child link="RR_calf"/>
    <origin xyz="0 0 -0.213"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="35.55" velocity="20.06" lower="-2.818" upper="-0.888"/>
  </joint>
  <joint name="RR_foot_fixed" type="fixed"><parent link="RR_calf"/><child link="RR_foot"/><origin xyz="0 0 -0.213"/></joint>
  <transmission name="FR_hip_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FR_hip_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="FR_hip_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="FR_thigh_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FR_thigh_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="FR_thigh_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="FR_calf_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FR_calf_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="FR_calf_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="FL_hip_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FL_hip_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="FL_hip_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="FL_thigh_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FL_thigh_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="FL_thigh_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="FL_calf_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FL_calf_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="FL_calf_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="RR_hip_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RR_hip_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="RR_hip_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="RR_thigh_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RR_thigh_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="RR_thigh_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="RR_calf_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RR_calf_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="RR_calf_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="RL_hip_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RL_hip_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="RL_hip_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="RL_thigh_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RL_thigh_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="RL_thigh_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="RL_calf_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RL_calf_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="RL_calf_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:rotor_inertia value="0.01"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
</robot>
