//! quadsim's truth as REP 103/105 messages. quadsim's own frames are REP 103's already (world
//! east-north-up, body forward-left-up), so a position or an attitude goes over as it is; what
//! changes is the frame a vector is given in: `nav_msgs/Odometry` has its twist in the child
//! frame (`base_link`), quadsim keeps the velocity in the world.

use nalgebra::Vector3;
use quadsim_core::VehicleState;

use crate::msg::geometry_msgs::{
    Point, Pose, PoseStamped, PoseWithCovariance, Quaternion, Transform, TransformStamped, Twist,
    TwistWithCovariance,
};
use crate::msg::nav_msgs::Odometry;
use crate::msg::std_msgs::Header;
use crate::msg::{Covariance6, Time};

/// The frame names of one vehicle (REP 105): the world-fixed frame its odometry is in and its
/// body frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VehicleFrames {
    /// The world-fixed frame (`odom`).
    pub odom: String,
    /// The body frame (`base_link`).
    pub base_link: String,
}

impl VehicleFrames {
    /// The frames of vehicle `name` of a swarm: its body `<name>/base_link` under the swarm's
    /// shared `odom` (every vehicle's pose in one world-fixed frame, one `/tf` tree).
    pub fn of_vehicle(name: &str) -> Self {
        Self {
            odom: "odom".to_string(),
            base_link: format!("{name}/base_link"),
        }
    }

    /// The frame of the vehicle's part `local` (a sensor, a beam: `front`, `range_0`), named as
    /// its body frame is: `q0/front` for `q0/base_link`, `front` for `base_link`.
    pub fn part(&self, local: &str) -> String {
        match self.base_link.rsplit_once('/') {
            Some((prefix, _)) => format!("{prefix}/{local}"),
            None => local.to_string(),
        }
    }
}

impl Default for VehicleFrames {
    fn default() -> Self {
        Self {
            odom: "odom".to_string(),
            base_link: "base_link".to_string(),
        }
    }
}

/// The pose of `state` (position and attitude in the world).
pub fn pose(state: &VehicleState) -> Pose {
    Pose {
        position: Point::from(state.position_world),
        orientation: Quaternion::from(state.attitude),
    }
}

/// The velocity of `state` in its body frame (FLU), m/s.
pub fn velocity_body(state: &VehicleState) -> Vector3<f64> {
    state
        .attitude
        .inverse_transform_vector(&state.velocity_world)
}

/// `nav_msgs/Odometry` of the true `state`: the pose in `odom`, the twist (velocity and body
/// rates) in `base_link`; the covariances zero (the truth).
pub fn odometry(state: &VehicleState, stamp: Time, frames: &VehicleFrames) -> Odometry {
    Odometry {
        header: Header::new(stamp, &frames.odom),
        child_frame_id: frames.base_link.clone(),
        pose: PoseWithCovariance {
            pose: pose(state),
            covariance: Covariance6::default(),
        },
        twist: TwistWithCovariance {
            twist: Twist {
                linear: velocity_body(state).into(),
                angular: state.rates_body.into(),
            },
            covariance: Covariance6::default(),
        },
    }
}

/// `geometry_msgs/PoseStamped` of `state` in `odom`.
pub fn pose_stamped(state: &VehicleState, stamp: Time, frames: &VehicleFrames) -> PoseStamped {
    PoseStamped {
        header: Header::new(stamp, &frames.odom),
        pose: pose(state),
    }
}

/// The transform `odom → base_link` of `state`, for `/tf`.
pub fn odom_to_base_link(
    state: &VehicleState,
    stamp: Time,
    frames: &VehicleFrames,
) -> TransformStamped {
    TransformStamped {
        header: Header::new(stamp, &frames.odom),
        child_frame_id: frames.base_link.clone(),
        transform: Transform {
            translation: state.position_world.into(),
            rotation: Quaternion::from(state.attitude),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn the_odometry_twist_is_in_the_body_frame_and_the_pose_in_the_world() {
        let mut state = VehicleState::at_rest(Vector3::new(1.0, 2.0, 3.0));
        // Yawed a quarter turn to the left: the body's forward is the world's north.
        state.attitude = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        state.velocity_world = Vector3::new(0.0, 1.5, 0.0);
        state.rates_body = Vector3::new(0.1, 0.2, 0.3);
        let odom = odometry(&state, Time::from_nanos(7), &VehicleFrames::default());
        assert_eq!(odom.header.frame_id, "odom");
        assert_eq!(odom.child_frame_id, "base_link");
        assert_eq!(odom.header.stamp.to_nanos(), 7);
        let v = odom.twist.twist.linear;
        assert!((v.x - 1.5).abs() < 1e-12 && v.y.abs() < 1e-12, "{v:?}");
        assert_eq!(odom.twist.twist.angular.z, 0.3);
        assert_eq!(odom.pose.pose.position.z, 3.0);
        let q = odom.pose.pose.orientation;
        let half = std::f64::consts::FRAC_PI_4;
        assert!((q.w - half.cos()).abs() < 1e-12 && (q.z - half.sin()).abs() < 1e-12);
    }

    #[test]
    fn a_swarm_vehicles_parts_are_named_under_its_name_in_the_shared_odom() {
        let q0 = VehicleFrames::of_vehicle("q0");
        assert_eq!(
            (q0.odom.as_str(), q0.base_link.as_str()),
            ("odom", "q0/base_link")
        );
        assert_eq!(q0.part("front"), "q0/front");
        assert_eq!(VehicleFrames::default().part("range_0"), "range_0");
        let mut transforms = Vec::new();
        let mount = quadsim_core::SensorMount::default();
        assert!(crate::messages::add_sensor_frames(
            &mut transforms,
            "front",
            &mount,
            true,
            &q0
        ));
        let named: Vec<(&str, &str)> = transforms
            .iter()
            .map(|t| (t.header.frame_id.as_str(), t.child_frame_id.as_str()))
            .collect();
        assert_eq!(
            named,
            [
                ("q0/base_link", "q0/front"),
                ("q0/front", "q0/front_optical")
            ]
        );
        // Once only.
        assert!(!crate::messages::add_sensor_frames(
            &mut transforms,
            "front",
            &mount,
            true,
            &q0
        ));
    }
}
