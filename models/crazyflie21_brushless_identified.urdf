<?xml version="1.0"?>
<!--
  The Crazyflie 2.1 Brushless of the IDSIA nano-drone benchmark identified by quadsim from the
  benchmark's 17 training flights (square runs 1-5, random1 and random2 runs 1-4, multisine runs
  1-4 of idsia-robotics/nanodrone-sysid-benchmark, branch model_export; the data are not in this
  repository, only the values measured from them), by docs/validation.md's command:
    quadsim identify models/crazyflie21_brushless.urdf (the 17 flight logs) with the options
      speeds-delay 2, one-thrust-constant and hold izz=2e-4
  Replay it with the speeds delayed by 2 samples (speeds-delay 2). izz is not identifiable
  from these flights and is held at 2e-4, the round value just inside the triangle inequality
  the fitted ixx and iyy allow; the inertia is an effective one (the measured speeds'
  differences turn the vehicle far less than the rigid-body torque map says), not the
  airframe's.
-->
<!--
  crazyflie21_brushless, identified by quadsim identify from 86623 sample intervals.
  The mass and the rotors' places and spins are kept from the vehicle file, the rest
  fitted by least squares; RMS residuals 8.214e-2 N (forces), 2.714e-3 N·m (moments).
  Each value ± its standard error.
  The flights yaw the vehicle against the file's spins: every rotor turns the other
  way here.
-->
<robot name="crazyflie21_brushless_identified">
  <link name="base_link">
    <inertial>
      <!-- com x -6.355835e-5 ± 3.0e-5, com y 1.561328e-4 ± 1.6e-5 m -->
      <origin xyz="-0.0000635583454995015 0.00015613284127560548 0" rpy="0 0 0"/>
      <mass value="0.045"/>
      <!-- ixx 1.839255e-4 ± 2.2e-6, iyy 3.800085e-4 ± 6.1e-6, izz 2.000000e-4 ± 0.0e0 kg·m² -->
      <inertia ixx="0.00018392550457250017" ixy="0" ixz="0" iyy="0.00038000848722366163" iyz="0" izz="0.0002"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.12 0.12 0.03"/>
      </geometry>
    </collision>
  </link>

  <quadsim version="1">
    <!-- drag x 3.553236e-1 ± 5.7e-3, y 3.132826e-1 ± 6.6e-3, z 5.703848e-1 ± 1.3e-2 1/s -->
    <drag linear="0.35532362368803316 0.3132825507082671 0.5703848137134746" angular="0 0 0"/>
    <!-- torque per thrust 2.722619e-3 ± 1.4e-4 m -->
    <rotors torque_per_thrust="0.0027226186015360033">
      <!-- thrust constant 3.756752e-8 ± 2.3e-11 N/(rad/s)² -->
      <rotor name="m1" xyz="0.0353 -0.0353 0" spin="ccw" motor_constant="0.000000037567523589185794" max_rot_velocity="2436" time_constant_up="0" time_constant_down="0"/>
      <!-- thrust constant 3.756752e-8 ± 2.3e-11 N/(rad/s)² -->
      <rotor name="m2" xyz="-0.0353 -0.0353 0" spin="cw" motor_constant="0.000000037567523589185794" max_rot_velocity="2436" time_constant_up="0" time_constant_down="0"/>
      <!-- thrust constant 3.756752e-8 ± 2.3e-11 N/(rad/s)² -->
      <rotor name="m3" xyz="-0.0353 0.0353 0" spin="ccw" motor_constant="0.000000037567523589185794" max_rot_velocity="2436" time_constant_up="0" time_constant_down="0"/>
      <!-- thrust constant 3.756752e-8 ± 2.3e-11 N/(rad/s)² -->
      <rotor name="m4" xyz="0.0353 0.0353 0" spin="cw" motor_constant="0.000000037567523589185794" max_rot_velocity="2436" time_constant_up="0" time_constant_down="0"/>
    </rotors>
  </quadsim>
</robot>
