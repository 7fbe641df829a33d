<?xml version="1.0"?>
<!--
  The quadrotor of Zhang, Shao et al., "Unknown input observer-based appointed-time funnel control
  for quadrotors", Aerospace Science and Technology 126 (2022) 107351, Table 1:
  m = 2 kg, J = diag(0.16, 0.16, 0.32) kg·m², l = 0.4 m, c = 0.05 m, k_p = 0.01, k_a = 0.012 (1/s).
  Plus layout: u_T = T1+T2+T3+T4, u_φ = l(T1 − T3), u_θ = l(T2 − T4), u_ψ = c(−T1 + T2 − T3 + T4),
  so rotors 1 and 3 sit on the body y axis and spin counter-clockwise, 2 and 4 on the x axis and spin
  clockwise. Rotors are limited to [0, 12] N (about 2.4× hover); worlds may declare ideal actuators.
  The <quadsim> element is documented in models/README.md.
-->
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
      <rotor name="rotor1" xyz="0 0.4 0" spin="ccw"/>
      <rotor name="rotor2" xyz="-0.4 0 0" spin="cw"/>
      <rotor name="rotor3" xyz="0 -0.4 0" spin="ccw"/>
      <rotor name="rotor4" xyz="0.4 0 0" spin="cw"/>
    </rotors>
  </quadsim>
</robot>
