<?xml version="1.0"?>
<robot name="paper_quad">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.16" ixy="0" ixz="0" iyy="0.16" iyz="0" izz="0.32"/>
    </inertial>
    <visual>
      <geometry>
        <cylinder radius="0.45" length="0.08"/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <!-- the rotor disc: arm length 0.4 m plus a 0.05 m propeller tip -->
        <cylinder radius="0.45" length="0.08"/>
      </geometry>
    </collision>
  </link>

  <quadsim version="1">
    <drag linear="0.01 0.01 0.01" angular="0.012 0.012 0.012"/>
    <rotors torque_per_thrust="0.05" min_thrust="0" max_thrust="12" time_constant="0">
      <rotor name="rotor1" xyz="0 0.4 0" spin="clockwise"/>
      <rotor name="rotor2" xyz="-0.4 0 0" spin="cw"/>
      <rotor name="rotor3" xyz="0 -0.4 0" spin="ccw"/>
      <rotor name="rotor4" xyz="0.4 0 0" spin="cw"/>
    </rotors>
  </quadsim>
</robot>
