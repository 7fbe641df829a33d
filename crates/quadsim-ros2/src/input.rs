//! The levels a ROS 2 node commands quadsim at, and what a received message becomes: a command
//! for the plant (the node is the controller) or a set-point for the world's own controller.

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::{Command, RotorVec, VehicleState};
use quadsim_model::VehicleModel;

use crate::frames::VehicleFrames;
use crate::msg::geometry_msgs::{PoseStamped, TwistStamped, WrenchStamped};
use crate::msg::std_msgs::Float64MultiArray;

/// The level a ROS 2 node commands the vehicle at (one per run).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InputLevel {
    /// The paper's own input: collective thrust along the body z axis and body torques, as
    /// `geometry_msgs/WrenchStamped` in `base_link` (`force.z` the thrust, N; `torque` N·m;
    /// `force.x`, `force.y` must be 0: a quadrotor's rotors make none). The node is the
    /// controller; the vehicle's mixer allocates the wrench to the rotors and saturates it as
    /// for any controller.
    ThrustTorque,
    /// Each rotor's speed, rad/s, quadsim's rotor order, as `std_msgs/Float64MultiArray`
    /// (`data`, one value per rotor): the node is the controller. Needs a vehicle with a motor
    /// model (its thrust constant); speeds are clamped to `[0, max_speed]`.
    RotorSpeeds,
    /// A position and yaw set-point, `geometry_msgs/PoseStamped` in `odom`, flown by the world's
    /// own controller (the funnel controller tracks it).
    Pose,
    /// A velocity set-point, `geometry_msgs/TwistStamped` in `odom` (world) or `base_link`
    /// (turned into the world by the attitude at that time); `angular.z` the yaw rate. Flown by
    /// the world's own controller along the position it integrates.
    Velocity,
}

impl InputLevel {
    /// Every level, as named on the command line.
    pub const ALL: [InputLevel; 4] = [
        InputLevel::ThrustTorque,
        InputLevel::RotorSpeeds,
        InputLevel::Pose,
        InputLevel::Velocity,
    ];

    /// Its name on the command line and in docs: `wrench`, `rotor_speeds`, `pose`, `velocity`.
    pub fn name(self) -> &'static str {
        match self {
            InputLevel::ThrustTorque => "wrench",
            InputLevel::RotorSpeeds => "rotor_speeds",
            InputLevel::Pose => "pose",
            InputLevel::Velocity => "velocity",
        }
    }

    /// The level named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.name() == name)
    }

    /// The topic the command comes on, relative to the vehicle's namespace.
    pub fn topic(self) -> &'static str {
        match self {
            InputLevel::ThrustTorque => "cmd_wrench",
            InputLevel::RotorSpeeds => "cmd_rotor_speeds",
            InputLevel::Pose => "cmd_pose",
            InputLevel::Velocity => "cmd_vel",
        }
    }

    /// Whether the node flies the vehicle itself (`true`) or gives the world's controller its
    /// set-point.
    pub fn is_direct(self) -> bool {
        matches!(self, InputLevel::ThrustTorque | InputLevel::RotorSpeeds)
    }
}

/// A set-point for the world's own controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setpoint {
    /// Be here, with this yaw.
    Pose {
        /// Position, world, m.
        position_world: Vector3<f64>,
        /// Yaw, rad.
        yaw_rad: f64,
    },
    /// Move at this velocity, turning at this yaw rate.
    Velocity {
        /// Velocity, world, m/s.
        velocity_world: Vector3<f64>,
        /// Yaw rate, rad/s.
        yaw_rate_rad_s: f64,
    },
}

/// What a received command asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NodeCommand {
    /// A command for the plant.
    Direct(Command),
    /// A set-point for the world's controller.
    Setpoint(Setpoint),
}

/// Why a received command was refused (the run holds the last one; a non-finite one ends the
/// run `non_finite` instead).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Refusal {
    /// The header names another frame than the level takes.
    #[error("frame_id `{got}` refused: this input takes {expected}")]
    WrongFrame {
        /// The frame given.
        got: String,
        /// What is taken.
        expected: String,
    },
    /// A number is NaN or infinite.
    #[error("not finite: {what}")]
    NonFinite {
        /// Which field.
        what: &'static str,
    },
    /// Rotor speeds for another number of rotors.
    #[error("{got} rotor speeds for a vehicle of {expected} rotors")]
    WrongLength {
        /// How many values came.
        got: usize,
        /// How many rotors.
        expected: usize,
    },
    /// A lateral force, which a quadrotor's rotors cannot make.
    #[error("force.x = {x}, force.y = {y}: a quadrotor's rotors make thrust along body z only")]
    LateralForce {
        /// force.x, N.
        x: f64,
        /// force.y, N.
        y: f64,
    },
}

fn check_frame(got: &str, allowed: &[&str]) -> Result<(), Refusal> {
    if allowed.contains(&got) {
        Ok(())
    } else {
        Err(Refusal::WrongFrame {
            got: got.to_string(),
            expected: allowed
                .iter()
                .map(|f| format!("`{f}`"))
                .collect::<Vec<_>>()
                .join(" or "),
        })
    }
}

fn finite(values: &[f64], what: &'static str) -> Result<(), Refusal> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Refusal::NonFinite { what })
    }
}

/// A wrench in `base_link` as the thrust-and-torque command.
pub fn from_wrench(msg: &WrenchStamped, frames: &VehicleFrames) -> Result<NodeCommand, Refusal> {
    check_frame(&msg.header.frame_id, &[&frames.base_link])?;
    let (f, t) = (msg.wrench.force, msg.wrench.torque);
    finite(&[f.x, f.y, f.z], "wrench.force")?;
    finite(&[t.x, t.y, t.z], "wrench.torque")?;
    if f.x != 0.0 || f.y != 0.0 {
        return Err(Refusal::LateralForce { x: f.x, y: f.y });
    }
    Ok(NodeCommand::Direct(Command::ThrustTorque {
        thrust_n: f.z,
        torque_body: t.into(),
    }))
}

/// Rotor speeds (rad/s) as rotor thrusts, through each rotor's motor model.
pub fn from_rotor_speeds(
    msg: &Float64MultiArray,
    model: &VehicleModel,
) -> Result<NodeCommand, Refusal> {
    let rotors = model.rotors();
    if msg.data.len() != rotors.len() {
        return Err(Refusal::WrongLength {
            got: msg.data.len(),
            expected: rotors.len(),
        });
    }
    finite(&msg.data, "rotor speeds")?;
    let mut thrusts = RotorVec::zeros(rotors.len());
    for (i, (rotor, speed)) in rotors.iter().zip(&msg.data).enumerate() {
        // Checked when the run is set up: every rotor has a motor model.
        if let Some(motor) = &rotor.motor {
            thrusts[i] = motor.thrust_n(speed.clamp(0.0, motor.max_speed_rad_s));
        }
    }
    Ok(NodeCommand::Direct(Command::RotorThrusts(thrusts)))
}

/// A pose in `odom` as a position-and-yaw set-point.
pub fn from_pose(msg: &PoseStamped, frames: &VehicleFrames) -> Result<NodeCommand, Refusal> {
    check_frame(&msg.header.frame_id, &[&frames.odom])?;
    let (p, q) = (msg.pose.position, msg.pose.orientation);
    finite(&[p.x, p.y, p.z], "pose.position")?;
    finite(&[q.x, q.y, q.z, q.w], "pose.orientation")?;
    let norm = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
    // An all-zero quaternion (a message left at its defaults) means no rotation.
    let yaw_rad = if norm < 1e-9 {
        0.0
    } else {
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
            .euler_angles()
            .2
    };
    Ok(NodeCommand::Setpoint(Setpoint::Pose {
        position_world: p.into(),
        yaw_rad,
    }))
}

/// A twist in `odom` or `base_link` as a velocity set-point (world frame).
pub fn from_twist(
    msg: &TwistStamped,
    frames: &VehicleFrames,
    state: &VehicleState,
) -> Result<NodeCommand, Refusal> {
    check_frame(&msg.header.frame_id, &[&frames.odom, &frames.base_link])?;
    let (v, w) = (msg.twist.linear, msg.twist.angular);
    finite(&[v.x, v.y, v.z], "twist.linear")?;
    finite(&[w.x, w.y, w.z], "twist.angular")?;
    let v: Vector3<f64> = v.into();
    let velocity_world = if msg.header.frame_id == frames.base_link {
        state.attitude.transform_vector(&v)
    } else {
        v
    };
    Ok(NodeCommand::Setpoint(Setpoint::Velocity {
        velocity_world,
        yaw_rate_rad_s: w.z,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg::geometry_msgs::{Pose, Wrench};
    use crate::msg::std_msgs::Header;
    use crate::msg::{Time, geometry_msgs};

    fn wrench(frame: &str, force: [f64; 3], torque: [f64; 3]) -> WrenchStamped {
        WrenchStamped {
            header: Header::new(Time::ZERO, frame),
            wrench: Wrench {
                force: Vector3::from(force).into(),
                torque: Vector3::from(torque).into(),
            },
        }
    }

    #[test]
    fn a_wrench_in_base_link_is_thrust_and_torque_and_other_frames_are_refused() {
        let frames = VehicleFrames::default();
        let c = from_wrench(
            &wrench("base_link", [0.0, 0.0, 9.0], [0.1, 0.0, -0.2]),
            &frames,
        );
        assert_eq!(
            c,
            Ok(NodeCommand::Direct(Command::ThrustTorque {
                thrust_n: 9.0,
                torque_body: Vector3::new(0.1, 0.0, -0.2)
            }))
        );
        let e = from_wrench(&wrench("odom", [0.0, 0.0, 9.0], [0.0; 3]), &frames).unwrap_err();
        assert!(matches!(e, Refusal::WrongFrame { .. }), "{e}");
        assert!(e.to_string().contains("`base_link`"), "{e}");
        let e = from_wrench(
            &wrench("base_link", [0.0, 0.0, f64::NAN], [0.0; 3]),
            &frames,
        );
        assert_eq!(
            e,
            Err(Refusal::NonFinite {
                what: "wrench.force"
            })
        );
        let e = from_wrench(&wrench("base_link", [1.0, 0.0, 9.0], [0.0; 3]), &frames);
        assert!(matches!(e, Err(Refusal::LateralForce { .. })));
    }

    #[test]
    fn a_pose_gives_its_yaw_and_a_body_twist_turns_into_the_world() {
        let frames = VehicleFrames::default();
        let q = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7);
        let msg = PoseStamped {
            header: Header::new(Time::ZERO, "odom"),
            pose: Pose {
                position: Vector3::new(1.0, 2.0, 3.0).into(),
                orientation: q.into(),
            },
        };
        match from_pose(&msg, &frames) {
            Ok(NodeCommand::Setpoint(Setpoint::Pose { yaw_rad, .. })) => {
                assert!((yaw_rad - 0.7).abs() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
        let mut state = VehicleState::at_rest(Vector3::zeros());
        state.attitude = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let twist = |frame: &str| TwistStamped {
            header: Header::new(Time::ZERO, frame),
            twist: geometry_msgs::Twist {
                linear: Vector3::new(1.0, 0.0, 0.0).into(),
                angular: Vector3::new(0.0, 0.0, 0.5).into(),
            },
        };
        match from_twist(&twist("base_link"), &frames, &state) {
            Ok(NodeCommand::Setpoint(Setpoint::Velocity { velocity_world, .. })) => {
                assert!((velocity_world - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
        assert!(from_twist(&twist("map"), &frames, &state).is_err());
    }
}
