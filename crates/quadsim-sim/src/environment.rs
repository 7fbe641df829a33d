use nalgebra::Vector3;
use serde::Serialize;

use crate::Obstacle;

/// What happens when the vehicle touches an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionPolicy {
    /// The run ends with [`crate::Outcome::Collision`] at the first contact.
    #[default]
    Stop,
    /// The contact is physical (rapier's contact response) and recorded; the run goes on.
    Continue,
}

/// A ray-cast range finder fixed to the vehicle: beams from the centre of mass along body-frame
/// directions, read every physics step.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeFinder {
    /// Unit beam directions in the body frame (at most `MAX_RANGES`).
    pub directions_body: Vec<Vector3<f64>>,
    /// Longest range, m: a beam that hits nothing reads this.
    pub max_range_m: f64,
}

/// Everything around the vehicle: its obstacles and what a contact with them does (shared
/// between runs; the sensors the vehicle carries are the plant's own settings:
/// [`crate::PlantConfig::range_finder`], [`crate::PlantConfig::ray_sensors`]).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Environment {
    /// Fixed obstacles (the ground among them, if any).
    pub obstacles: Vec<Obstacle>,
    /// What a contact does.
    pub on_collision: CollisionPolicy,
}

/// One contact between the vehicle and an obstacle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Contact {
    /// When it began, s.
    pub time_s: f64,
    /// The obstacle's name.
    pub obstacle: String,
    /// A contact point, world frame, m.
    pub point_world: [f64; 3],
    /// Penetration depth at that point, m (≥ 0).
    pub depth_m: f64,
}
