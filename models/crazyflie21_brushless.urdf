<?xml version="1.0"?>
<!--
  A Crazyflie 2.1 Brushless (Bitcraze) with rotor-speed motors, with the parameters of the physics
  model of Busetto, Cereda, Forgione, Maroni, Piga, Palossi, "Nonlinear System Identification for
  a Nano-drone Benchmark", Control Engineering Practice 172 (2026) 106871 (the values as the
  benchmark's physics baseline uses them, idsia-robotics/nanodrone-sysid-benchmark): mass 0.045 kg,
  J = diag(2.3951e-5, 2.3951e-5, 3.2347e-6) kg·m², thrust Kt ω² with Kt = 3.72e-8 N/(rad/s)², yaw
  torque Kc ω² with Kc = 7.74e-12 N·m/(rad/s)² (torque per thrust Kc/Kt = 2.0806e-4 m), rotors
  0.0353 m from the centre along x and along y, a thrust-to-weight ratio of 2 (the largest speed
  √(2·m·g/4/Kt) = 2436 rad/s). Motors M1 front right, M2 rear right, M3 rear left, M4 front left;
  M1 and M3 turn clockwise, M2 and M4 counter-clockwise (the signs of the benchmark's torque map).
  The benchmark's motor speeds are its eRPM telemetry divided by 6·60/2π. No drag, no motor lag
  (the speeds are measured). The 0.12 × 0.12 × 0.03 m box is a collision shape written for
  quadsim, not a published one.
-->
<robot name="crazyflie21_brushless">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="2.3951e-5" ixy="0" ixz="0" iyy="2.3951e-5" iyz="0" izz="3.2347e-6"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.12 0.12 0.03"/>
      </geometry>
    </collision>
  </link>

  <quadsim version="1">
    <rotors torque_per_thrust="2.0806e-4" motor_constant="3.72e-08" max_rot_velocity="2436"
            time_constant_up="0" time_constant_down="0">
      <rotor name="m1" xyz="0.0353 -0.0353 0" spin="cw"/>
      <rotor name="m2" xyz="-0.0353 -0.0353 0" spin="ccw"/>
      <rotor name="m3" xyz="-0.0353 0.0353 0" spin="cw"/>
      <rotor name="m4" xyz="0.0353 0.0353 0" spin="ccw"/>
    </rotors>
  </quadsim>
</robot>
