<?xml version="1.0"?>
<!--
  tests/data: models/iris.urdf with linear drag (0.12, 0.15, 0.25 1/s) and motors that follow
  their command at once, for the identification tests (the values they must give back).

  An iris-class quadrotor (3DR Iris) with rotor-speed motors, after PX4's SITL model of it
  (PX4/sitl_gazebo, models/iris/iris.sdf, BSD-3-Clause): mass 1.5 kg, J = diag(0.029125,
  0.029125, 0.055225) kg·m², rotors at (±0.13, ∓0.22 / ±0.2, 0.023) m, the motor plugin's
  motorConstant 8.54858e-06 N/(rad/s)², momentConstant 0.06 m, maxRotVelocity 1100 rad/s,
  timeConstantUp 0.0125 s and timeConstantDown 0.025 s. The 0.47 × 0.47 × 0.11 m box is its
  collision shape there. Rotor 0 front right and rotor 1 rear left turn counter-clockwise, rotor 2
  front left and rotor 3 rear right clockwise, as in the SDF. No drag (the SDF's rotor drag is a
  per-rotor model quadsim does not have).
-->
<robot name="iris">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.029125" ixy="0" ixz="0" iyy="0.029125" iyz="0" izz="0.055225"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.47 0.47 0.11"/>
      </geometry>
    </collision>
  </link>

  <quadsim version="1">
    <drag linear="0.12 0.15 0.25"/>
    <ground_effect rotor_radius="0.127"/>  <!-- 10-inch propellers -->
    <rotors torque_per_thrust="0.06" motor_constant="8.54858e-06" max_rot_velocity="1100"
            time_constant_up="0" time_constant_down="0">
      <rotor name="rotor_0" xyz="0.13 -0.22 0.023" spin="ccw"/>
      <rotor name="rotor_1" xyz="-0.13 0.2 0.023" spin="ccw"/>
      <rotor name="rotor_2" xyz="0.13 0.22 0.023" spin="cw"/>
      <rotor name="rotor_3" xyz="-0.13 -0.2 0.023" spin="cw"/>
    </rotors>
  </quadsim>
</robot>
