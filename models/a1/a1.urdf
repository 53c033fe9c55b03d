<?xml version="1.0"?>
<!-- quad_drake Unitree A1-class quadruped, primitive geometry. Every number and its source: README.md beside this file. -->
<robot name="a1" xmlns:drake="http://drake.mit.edu">
  <material name="trunk_grey"><color rgba="0.55 0.57 0.62 1"/></material>
  <material name="leg_dark"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="foot_black"><color rgba="0.05 0.05 0.05 1"/></material>
  <link name="base"/>
  <joint name="floating_base" type="fixed"><parent link="base"/><child link="trunk"/><origin xyz="0 0 0"/></joint>
  <link name="trunk">
    <inertial>
      <origin xyz="0 0.0041 -0.0005"/>
      <mass value="4.713"/>
      <inertia ixx="0.0158533" ixy="-3.66e-05" ixz="-6.11e-05" iyy="0.0377999" iyz="-2.75e-05" izz="0.0456542"/>
    </inertial>
    <visual><geometry><box size="0.267 0.194 0.114"/></geometry><material name="trunk_grey"/></visual>
  </link>
  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed"><parent link="trunk"/><child link="imu_link"/><origin xyz="0 0 0"/></joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.003311 0.000635 3.1e-05" rpy="1.5665688 0.0017909104 1.5985835"/>
      <mass value="0.696"/>
      <inertia ixx="0.000807752" ixy="0" ixz="0" iyy="0.00055293" iyz="0" izz="0.000468983"/>
    </inertial>
    <visual><origin xyz="0 0.042525 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.08505"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.003237 -0.022327 -0.027326" rpy="0.00447818725 -0.0819676655 0.0159519524"/>
      <mass value="1.013"/>
      <inertia ixx="0.00555739" ixy="0" ixz="0" iyy="0.00513936" iyz="0" izz="0.00133944"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1"/><geometry><box size="0.034 0.0245 0.2"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.00472659 0 -0.131975" rpy="0.0499354397 -0 1.57079633"/>
      <mass value="0.226"/>
      <inertia ixx="0.00340344" ixy="0" ixz="0" iyy="0.00339393" iyz="0" izz="3.54834e-05"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.01" length="0.2"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FL_foot">
    <visual><geometry><sphere radius="0.02"/></geometry><material name="foot_black"/></visual>
    <collision name="FL_foot_collision">
      <geometry><sphere radius="0.02"/></geometry>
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
    <origin xyz="0.183 0.047 0"/><axis xyz="1 0 0"/>
    <dynamics damping="1.0"/>
    <limit effort="33.5" velocity="21.0" lower="-0.802851" upper="0.802851"/>
  </joint>
  <joint name="FL_thigh_joint" type="revolute">
    <parent link="FL_hip"/><child link="FL_thigh"/>
    <origin xyz="0 0.08505 0"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="33.5" velocity="21.0" lower="-1.0472" upper="4.18879"/>
  </joint>
  <joint name="FL_calf_joint" type="revolute">
    <parent link="FL_thigh"/><child link="FL_calf"/>
    <origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="33.5" velocity="21.0" lower="-2.69653" upper="-0.916298"/>
  </joint>
  <joint name="FL_foot_fixed" type="fixed"><parent link="FL_calf"/><child link="FL_foot"/><origin xyz="0 0 -0.2"/></joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.003311 -0.000635 3.1e-05" rpy="1.5665688 -0.0017909104 1.54300915"/>
      <mass value="0.696"/>
      <inertia ixx="0.000807752" ixy="0" ixz="0" iyy="0.00055293" iyz="0" izz="0.000468983"/>
    </inertial>
    <visual><origin xyz="0 -0.042525 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.08505"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.003237 0.022327 -0.027326" rpy="-0.00447818725 -0.0819676655 -0.0159519524"/>
      <mass value="1.013"/>
      <inertia ixx="0.00555739" ixy="0" ixz="0" iyy="0.00513936" iyz="0" izz="0.00133944"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1"/><geometry><box size="0.034 0.0245 0.2"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.00472659 0 -0.131975" rpy="0.0499354397 -0 1.57079633"/>
      <mass value="0.226"/>
      <inertia ixx="0.00340344" ixy="0" ixz="0" iyy="0.00339393" iyz="0" izz="3.54834e-05"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.01" length="0.2"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="FR_foot">
    <visual><geometry><sphere radius="0.02"/></geometry><material name="foot_black"/></visual>
    <collision name="FR_foot_collision">
      <geometry><sphere radius="0.02"/></geometry>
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
    <origin xyz="0.183 -0.047 0"/><axis xyz="1 0 0"/>
    <dynamics damping="1.0"/>
    <limit effort="33.5" velocity="21.0" lower="-0.802851" upper="0.802851"/>
  </joint>
  <joint name="FR_thigh_joint" type="revolute">
    <parent link="FR_hip"/><child link="FR_thigh"/>
    <origin xyz="0 -0.08505 0"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="33.5" velocity="21.0" lower="-1.0472" upper="4.18879"/>
  </joint>
  <joint name="FR_calf_joint" type="revolute">
    <parent link="FR_thigh"/><child link="FR_calf"/>
    <origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="33.5" velocity="21.0" lower="-2.69653" upper="-0.916298"/>
  </joint>
  <joint name="FR_foot_fixed" type="fixed"><parent link="FR_calf"/><child link="FR_foot"/><origin xyz="0 0 -0.2"/></joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.003311 0.000635 3.1e-05" rpy="1.57502386 0.0017909104 1.54300915"/>
      <mass value="0.696"/>
      <inertia ixx="0.000807752" ixy="0" ixz="0" iyy="0.00055293" iyz="0" izz="0.000468983"/>
    </inertial>
    <visual><origin xyz="0 0.042525 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.08505"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="-0.003237 -0.022327 -0.027326" rpy="0.00447818725 -0.0819676655 0.0159519524"/>
      <mass value="1.013"/>
      <inertia ixx="0.00555739" ixy="0" ixz="0" iyy="0.00513936" iyz="0" izz="0.00133944"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1"/><geometry><box size="0.034 0.0245 0.2"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0.00472659 0 -0.131975" rpy="0.0499354397 -0 1.57079633"/>
      <mass value="0.226"/>
      <inertia ixx="0.00340344" ixy="0" ixz="0" iyy="0.00339393" iyz="0" izz="3.54834e-05"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.01" length="0.2"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RL_foot">
    <visual><geometry><sphere radius="0.02"/></geometry><material name="foot_black"/></visual>
    <collision name="RL_foot_collision">
      <geometry><sphere radius="0.02"/></geometry>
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
    <origin xyz="-0.183 0.047 0"/><axis xyz="1 0 0"/>
    <dynamics damping="1.0"/>
    <limit effort="33.5" velocity="21.0" lower="-0.802851" upper="0.802851"/>
  </joint>
  <joint name="RL_thigh_joint" type="revolute">
    <parent link="RL_hip"/><child link="RL_thigh"/>
    <origin xyz="0 0.08505 0"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="33.5" velocity="21.0" lower="-1.0472" upper="4.18879"/>
  </joint>
  <joint name="RL_calf_joint" type="revolute">
    <parent link="RL_thigh"/><child link="RL_calf"/>
    <origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="33.5" velocity="21.0" lower="-2.69653" upper="-0.916298"/>
  </joint>
  <joint name="RL_foot_fixed" type="fixed"><parent link="RL_calf"/><child link="RL_foot"/><origin xyz="0 0 -0.2"/></joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.003311 -0.000635 3.1e-05" rpy="1.57502386 -0.0017909104 1.5985835"/>
      <mass value="0.696"/>
      <inertia ixx="0.000807752" ixy="0" ixz="0" iyy="0.00055293" iyz="0" izz="0.000468983"/>
    </inertial>
    <visual><origin xyz="0 -0.042525 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.08505"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="-0.003237 0.022327 -0.027326" rpy="-0.00447818725 -0.0819676655 -0.0159519524"/>
      <mass value="1.013"/>
      <inertia ixx="0.00555739" ixy="0" ixz="0" iyy="0.00513936" iyz="0" izz="0.00133944"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1"/><geometry><box size="0.034 0.0245 0.2"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0.00472659 0 -0.131975" rpy="0.0499354397 -0 1.57079633"/>
      <mass value="0.226"/>
      <inertia ixx="0.00340344" ixy="0" ixz="0" iyy="0.00339393" iyz="0" izz="3.54834e-05"/>
    </inertial>
    <visual><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.01" length="0.2"/></geometry><material name="leg_dark"/></visual>
  </link>
  <link name="RR_foot">
    <visual><geometry><sphere radius="0.02"/></geometry><material name="foot_black"/></visual>
    <collision name="RR_foot_collision">
      <geometry><sphere radius="0.02"/></geometry>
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
    <origin xyz="-0.183 -0.047 0"/><axis xyz="1 0 0"/>
    <dynamics damping="1.0"/>
    <limit effort="33.5" velocity="21.0" lower="-0.802851" upper="0.802851"/>
  </joint>
  <joint name="RR_thigh_joint" type="revolute">
    <parent link="RR_hip"/><child link="RR_thigh"/>
    <origin xyz="0 -0.08505 0"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="33.5" velocity="21.0" lower="-1.0472" upper="4.18879"/>
  </joint>
  <joint name="RR_calf_joint" type="revolute">
    <parent link="RR_thigh"/><child link="RR_calf"/>
    <origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <dynamics damping="2.0"/>
    <limit effort="33.5" velocity="21.0" lower="-2.69653" upper="-0.916298"/>
  </joint>
  <joint name="RR_foot_fixed" type="fixed"><parent link="RR_calf"/><child link="RR_foot"/><origin xyz="0 0 -0.2"/></joint>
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
