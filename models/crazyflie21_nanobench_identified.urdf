<?xml version="1.0"?>
<!--
  The NanoBench Crazyflie 2.1 identified by quadsim from the 19 rep2 flights of
  syediu/nanobench-iros2026 (BSD-3) read through models/crazyflie21_nanobench_pwm_map.json, by
  docs/validation.md's command:
    quadsim identify models/crazyflie21.urdf (the 19 flight logs) with the options
      speeds-delay 4, one-thrust-constant and hold izz=3e-4,torque_per_thrust
  Replay it with the speeds delayed by 4 samples on logs read through the same PWM map. izz
  and the torque per thrust are not identifiable from these flights (little yaw): the torque
  per thrust is held at the published file's, izz at 3e-4 inside the triangle inequality the
  fitted ixx and iyy allow; the inertia is an effective one, not the airframe's.
-->
<!--
  crazyflie21, identified by quadsim identify from 57483 sample intervals.
  The mass and the rotors' places and spins are kept from the vehicle file, the rest
  fitted by least squares; RMS residuals 7.409e-3 N (forces), 2.265e-3 N·m (moments).
  Each value ± its standard error.
-->
<robot name="crazyflie21_identified">
  <link name="base_link">
    <inertial>
      <!-- com x 2.062335e-4 ± 5.9e-5, com y 4.094964e-4 ± 2.7e-5 m -->
      <origin xyz="0.00020623346648293507 0.0004094963920516585 0" rpy="0 0 0"/>
      <mass value="0.027"/>
      <!-- ixx 1.735803e-4 ± 6.2e-6, iyy 2.723255e-4 ± 2.2e-5, izz 3.000000e-4 ± 0.0e0 kg·m² -->
      <inertia ixx="0.0001735803014420589" ixy="0" ixz="0" iyy="0.00027232550603720337" iyz="0" izz="0.0003"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.06" length="0.025"/>
      </geometry>
    </collision>
  </link>

  <quadsim version="1">
    <!-- drag x 4.090438e-1 ± 3.4e-3, y 4.011702e-1 ± 3.2e-3, z 3.028749e-2 ± 5.7e-3 1/s -->
    <drag linear="0.4090438372328455 0.40117016785281717 0.03028749400508563" angular="0 0 0"/>
    <!-- torque per thrust 2.512700e-2 ± 0.0e0 m -->
    <rotors torque_per_thrust="0.025127">
      <!-- thrust constant 2.882571e-8 ± 3.4e-12 N/(rad/s)² -->
      <rotor name="m1" xyz="0.028 -0.028 0" spin="ccw" motor_constant="0.000000028825709442801756" max_rot_velocity="2268.9" time_constant_up="0" time_constant_down="0"/>
      <!-- thrust constant 2.882571e-8 ± 3.4e-12 N/(rad/s)² -->
      <rotor name="m2" xyz="-0.028 -0.028 0" spin="cw" motor_constant="0.000000028825709442801756" max_rot_velocity="2268.9" time_constant_up="0" time_constant_down="0"/>
      <!-- thrust constant 2.882571e-8 ± 3.4e-12 N/(rad/s)² -->
      <rotor name="m3" xyz="-0.028 0.028 0" spin="ccw" motor_constant="0.000000028825709442801756" max_rot_velocity="2268.9" time_constant_up="0" time_constant_down="0"/>
      <!-- thrust constant 2.882571e-8 ± 3.4e-12 N/(rad/s)² -->
      <rotor name="m4" xyz="0.028 0.028 0" spin="cw" motor_constant="0.000000028825709442801756" max_rot_velocity="2268.9" time_constant_up="0" time_constant_down="0"/>
    </rotors>
  </quadsim>
</robot>
