<?xml version="1.0"?>
<!--
  A Crazyflie 2.1 (Bitcraze, brushed motors) with rotor-speed motors, for replaying the NanoBench
  flights (Ullah & Baca, arXiv 2603.09908; docs/validation.md), with the published parameters
  gym-pybullet-drones uses for its Crazyflie 2.x (models/gym-pybullet-drones/cf2x.urdf, MIT; after
  Förster's identification of the Crazyflie 2.0 and Landry's thesis, both cited there): mass
  0.027 kg, J = diag(1.4e-5, 1.4e-5, 2.17e-5) kg·m², thrust kf·rpm² with kf = 3.16e-10 N/rpm²
  (2.8816e-8 N/(rad/s)²), drag torque km·rpm² with km = 7.94e-12 N·m/rpm² (torque per thrust
  km/kf = 0.025127 m), the rotors at (±0.028, ±0.028) m (cf2x.urdf's prop links, arm 0.0397 m).
  Motors M1 front right, M2 rear right, M3 rear left, M4 front left (NanoBench's motor_motor_m1 …
  m4 and cf2x.urdf's prop0 … prop3), M1 and M3 counter-clockwise (quadsim's reading of cf2x.urdf).
  The largest speed is that of the largest PWM command, 65535, through gym-pybullet-drones' PWM
  map 0.2685·PWM + 4070.3 rpm (DSLPIDControl): 21666 rpm = 2268.9 rad/s. No drag, no motor lag:
  the replay gets the rotor speeds from a PWM map (quadsim.datasets.PwmThrustMap). The collision
  cylinder is cf2x.urdf's.
-->
<robot name="crazyflie21">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.027"/>
      <inertia ixx="1.4e-5" ixy="0" ixz="0" iyy="1.4e-5" iyz="0" izz="2.17e-5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.06" length="0.025"/>
      </geometry>
    </collision>
  </link>

  <quadsim version="1">
    <rotors torque_per_thrust="0.025127" motor_constant="2.8816e-8" max_rot_velocity="2268.9"
            time_constant_up="0" time_constant_down="0">
      <rotor name="m1" xyz="0.028 -0.028 0" spin="ccw"/>
      <rotor name="m2" xyz="-0.028 -0.028 0" spin="cw"/>
      <rotor name="m3" xyz="-0.028 0.028 0" spin="ccw"/>
      <rotor name="m4" xyz="0.028 0.028 0" spin="cw"/>
    </rotors>
  </quadsim>
</robot>
