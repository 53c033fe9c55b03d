<?xml version="1.0"?>
<!-- quad_drake quadruped: trunk + four 3-DOF legs. Parameters and provenance: README.md beside this file. -->
<robot name="quadruped" xmlns:drake="http://drake.mit.edu">
  <material name="trunk_grey"><color rgba="0.55 0.57 0.62 1"/></material>
  <material name="leg_blue"><color rgba="0.20 0.35 0.70 1"/></material>
  <material name="foot_black"><color rgba="0.1 0.1 0.1 1"/></material>
  <link name="trunk">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="16.0"/>
      <!-- solid box 1.5 x 0.5 x 0.2 m -->
      <inertia ixx="0.386667" ixy="0" ixz="0" iyy="3.053333" iyz="0" izz="3.333333"/>
    </inertial>
    <visual>
      <geometry><box size="1.5 0.5 0.2"/></geometry>
      <material name="trunk_grey"/>
    </visual>
  </link>
  <link name="FL_hip">
    <inertial>
      <origin xyz="0 0.2 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.018" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.018"/>
    </inertial>
    <visual>
      <origin xyz="0 0.2 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.4"/></geometry>
      <material name="leg_blue"/>
    </visual>
  </link>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="1.74"/>
      <inertia ixx="0.735" ixy="0" ixz="0" iyy="0.735" iyz="0" izz="0.435"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.035" length="1.0"/></geometry>
      <material name="leg_blue"/>
    </visual>
  </link>
  <link name="FL_shank">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="1.3"/>
      <inertia ixx="0.549" ixy="0" ixz="0" iyy="0.549" iyz="0" izz="0.325"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.025" length="1.0"/></geometry>
      <material name="leg_blue"/>
    </visual>
    <visual name="FL_foot_visual">
      <origin xyz="0 0 -1.0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="foot_black"/>
    </visual>
    <collision name="FL_foot">
      <origin xyz="0 0 -1.0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="0.6"/>
        <drake:mu_static value="0.6"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="20.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <frame name="FL_hip_frame" link="trunk" xyz="0.75 0.25 0" rpy="0 0 0"/>
  <frame name="FL_foot" link="FL_shank" xyz="0 0 -1.0" rpy="0 0 0"/>
  <joint name="FL_hip_abad" type="revolute">
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <origin xyz="0.75 0.25 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <joint name="FL_hip_pitch" type="revolute">
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <origin xyz="0 0.4 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <joint name="FL_knee" type="revolute">
    <parent link="FL_thigh"/>
    <child link="FL_shank"/>
    <origin xyz="0 0 -1.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="0 -0.2 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.018" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.018"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.2 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.4"/></geometry>
      <material name="leg_blue"/>
    </visual>
  </link>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="1.74"/>
      <inertia ixx="0.735" ixy="0" ixz="0" iyy="0.735" iyz="0" izz="0.435"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.035" length="1.0"/></geometry>
      <material name="leg_blue"/>
    </visual>
  </link>
  <link name="FR_shank">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="1.3"/>
      <inertia ixx="0.549" ixy="0" ixz="0" iyy="0.549" iyz="0" izz="0.325"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.025" length="1.0"/></geometry>
      <material name="leg_blue"/>
    </visual>
    <visual name="FR_foot_visual">
      <origin xyz="0 0 -1.0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="foot_black"/>
    </visual>
    <collision name="FR_foot">
      <origin xyz="0 0 -1.0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="0.6"/>
        <drake:mu_static value="0.6"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="20.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <frame name="FR_hip_frame" link="trunk" xyz="0.75 -0.25 0" rpy="0 0 0"/>
  <frame name="FR_foot" link="FR_shank" xyz="0 0 -1.0" rpy="0 0 0"/>
  <joint name="FR_hip_abad" type="revolute">
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <origin xyz="0.75 -0.25 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <joint name="FR_hip_pitch" type="revolute">
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <origin xyz="0 -0.4 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <joint name="FR_knee" type="revolute">
    <parent link="FR_thigh"/>
    <child link="FR_shank"/>
    <origin xyz="0 0 -1.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0 0.2 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.018" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.018"/>
    </inertial>
    <visual>
      <origin xyz="0 0.2 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.4"/></geometry>
      <material name="leg_blue"/>
    </visual>
  </link>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="1.74"/>
      <inertia ixx="0.735" ixy="0" ixz="0" iyy="0.735" iyz="0" izz="0.435"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.035" length="1.0"/></geometry>
      <material name="leg_blue"/>
    </visual>
  </link>
  <link name="RL_shank">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="1.3"/>
      <inertia ixx="0.549" ixy="0" ixz="0" iyy="0.549" iyz="0" izz="0.325"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.025" length="1.0"/></geometry>
      <material name="leg_blue"/>
    </visual>
    <visual name="RL_foot_visual">
      <origin xyz="0 0 -1.0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="foot_black"/>
    </visual>
    <collision name="RL_foot">
      <origin xyz="0 0 -1.0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="0.6"/>
        <drake:mu_static value="0.6"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="20.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <frame name="RL_hip_frame" link="trunk" xyz="-0.75 0.25 0" rpy="0 0 0"/>
  <frame name="RL_foot" link="RL_shank" xyz="0 0 -1.0" rpy="0 0 0"/>
  <joint name="RL_hip_abad" type="revolute">
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <origin xyz="-0.75 0.25 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <joint name="RL_hip_pitch" type="revolute">
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <origin xyz="0 0.4 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <joint name="RL_knee" type="revolute">
    <parent link="RL_thigh"/>
    <child link="RL_shank"/>
    <origin xyz="0 0 -1.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0 -0.2 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.018" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.018"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.2 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.4"/></geometry>
      <material name="leg_blue"/>
    </visual>
  </link>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="1.74"/>
      <inertia ixx="0.735" ixy="0" ixz="0" iyy="0.735" iyz="0" izz="0.435"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.035" length="1.0"/></geometry>
      <material name="leg_blue"/>
    </visual>
  </link>
  <link name="RR_shank">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="1.3"/>
      <inertia ixx="0.549" ixy="0" ixz="0" iyy="0.549" iyz="0" izz="0.325"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.025" length="1.0"/></geometry>
      <material name="leg_blue"/>
    </visual>
    <visual name="RR_foot_visual">
      <origin xyz="0 0 -1.0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="foot_black"/>
    </visual>
    <collision name="RR_foot">
      <origin xyz="0 0 -1.0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="0.6"/>
        <drake:mu_static value="0.6"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="20.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <frame name="RR_hip_frame" link="trunk" xyz="-0.75 -0.25 0" rpy="0 0 0"/>
  <frame name="RR_foot" link="RR_shank" xyz="0 0 -1.0" rpy="0 0 0"/>
  <joint name="RR_hip_abad" type="revolute">
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <origin xyz="-0.75 -0.25 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <joint name="RR_hip_pitch" type="revolute">
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <origin xyz="0 -0.4 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <joint name="RR_knee" type="revolute">
    <parent link="RR_thigh"/>
    <child link="RR_shank"/>
    <origin xyz="0 0 -1.0"/>
    <axis xyz="0 1 0"/>
    <limit effort="500" velocity="100"/>
  </joint>
  <transmission name="FL_hip_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FL_hip_abad"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="FL_hip_abad_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="FL_hip_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FL_hip_pitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="FL_hip_pitch_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="FL_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FL_knee"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="FL_knee_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="FR_hip_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FR_hip_abad"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="FR_hip_abad_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="FR_hip_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FR_hip_pitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="FR_hip_pitch_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="FR_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FR_knee"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="FR_knee_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="RL_hip_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RL_hip_abad"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RL_hip_abad_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="RL_hip_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RL_hip_pitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RL_hip_pitch_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="RL_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RL_knee"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RL_knee_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="RR_hip_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RR_hip_abad"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RR_hip_abad_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="RR_hip_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RR_hip_pitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RR_hip_pitch_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="RR_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RR_knee"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RR_knee_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
