//! How a run ended, as a typed value: the simulator's verdict, which sinks receive too.

use serde::Serialize;

/// How a run ended. A controller that diverges is an outcome, not an error.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Outcome {
    /// The whole duration was flown.
    Completed,
    /// A NaN or an infinity appeared.
    NonFinite {
        /// When, s.
        time_s: f64,
        /// Where it was seen: `"controller command"` or `"vehicle state"`.
        what: &'static str,
    },
    /// The vehicle touched an obstacle (with `on_collision = "stop"`).
    Collision {
        /// When, s.
        time_s: f64,
        /// The obstacle's name.
        obstacle: String,
        /// A contact point, world frame, m.
        point_world: [f64; 3],
    },
    /// The vehicle touched another vehicle of its swarm.
    VehicleCollision {
        /// When, s.
        time_s: f64,
        /// The other vehicle's name.
        other_vehicle: String,
        /// A contact point, world frame, m.
        point_world: [f64; 3],
    },
    /// The swarm's run ended at another vehicle's contact (a swarm whose first contact stops
    /// every vehicle).
    SwarmStopped {
        /// When, s.
        time_s: f64,
        /// The contact that stopped it: `"<vehicle> and <vehicle or obstacle>"`.
        contact: String,
    },
    /// The run was stopped from outside (Ctrl-C) before its end.
    Interrupted {
        /// When, s.
        time_s: f64,
    },
    /// The vehicle left the world bounds.
    FlyAway {
        /// When, s.
        time_s: f64,
        /// Where it was, world frame, m.
        position_world: [f64; 3],
    },
    /// The flight firmware in the loop stopped answering (software in the loop): nothing came
    /// for `waited_s` of wall-clock time.
    FirmwareSilent {
        /// When (simulated time), s.
        time_s: f64,
        /// How long the bridge waited, wall-clock s.
        waited_s: f64,
    },
    /// The flight firmware in the loop restarted (its frame count went back): this run ends,
    /// and a bridge starts the world again from its beginning for the restarted firmware.
    FirmwareRestarted {
        /// When (simulated time), s.
        time_s: f64,
        /// The frame count the restarted firmware sent.
        frame_count: u32,
    },
    /// A controller node in lockstep (a ROS 2 node flying the vehicle) sent no command stamped
    /// with the control period's time for `waited_s` of wall-clock time.
    NodeSilent {
        /// When (simulated time), s.
        time_s: f64,
        /// How long the bridge waited, wall-clock s.
        waited_s: f64,
        /// The topic the command was awaited on.
        topic: String,
    },
}

impl Outcome {
    /// The outcome's name, as in JSON.
    pub fn kind(&self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::NonFinite { .. } => "non_finite",
            Outcome::FlyAway { .. } => "fly_away",
            Outcome::Collision { .. } => "collision",
            Outcome::VehicleCollision { .. } => "vehicle_collision",
            Outcome::SwarmStopped { .. } => "swarm_stopped",
            Outcome::Interrupted { .. } => "interrupted",
            Outcome::FirmwareSilent { .. } => "firmware_silent",
            Outcome::FirmwareRestarted { .. } => "firmware_restarted",
            Outcome::NodeSilent { .. } => "node_silent",
        }
    }

    /// When it happened, s (`None` for a completed run: at its end).
    pub fn time_s(&self) -> Option<f64> {
        match self {
            Outcome::Completed => None,
            Outcome::NonFinite { time_s, .. }
            | Outcome::Collision { time_s, .. }
            | Outcome::VehicleCollision { time_s, .. }
            | Outcome::SwarmStopped { time_s, .. }
            | Outcome::Interrupted { time_s }
            | Outcome::FlyAway { time_s, .. }
            | Outcome::FirmwareSilent { time_s, .. }
            | Outcome::FirmwareRestarted { time_s, .. }
            | Outcome::NodeSilent { time_s, .. } => Some(*time_s),
        }
    }

    /// True for [`Outcome::Completed`].
    pub fn is_completed(&self) -> bool {
        matches!(self, Outcome::Completed)
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Completed => write!(f, "completed"),
            Outcome::NonFinite { time_s, what } => {
                write!(f, "non_finite: {what} not finite at t = {time_s:.3} s")
            }
            Outcome::Collision {
                time_s,
                obstacle,
                point_world: p,
            } => write!(
                f,
                "collision: hit {obstacle} at t = {time_s:.3} s at ({:.2}, {:.2}, {:.2}) m",
                p[0], p[1], p[2]
            ),
            Outcome::VehicleCollision {
                time_s,
                other_vehicle,
                point_world: p,
            } => write!(
                f,
                "vehicle_collision: hit vehicle {other_vehicle} at t = {time_s:.3} s at ({:.2}, \
                 {:.2}, {:.2}) m",
                p[0], p[1], p[2]
            ),
            Outcome::SwarmStopped { time_s, contact } => write!(
                f,
                "swarm_stopped: the swarm stopped at t = {time_s:.3} s at the contact of {contact}"
            ),
            Outcome::Interrupted { time_s } => {
                write!(f, "interrupted: stopped at t = {time_s:.3} s")
            }
            Outcome::FirmwareSilent { time_s, waited_s } => write!(
                f,
                "firmware_silent: the firmware sent nothing for {waited_s:.1} s (wall clock) at t = {time_s:.3} s"
            ),
            Outcome::FirmwareRestarted {
                time_s,
                frame_count,
            } => write!(
                f,
                "firmware_restarted: the firmware restarted (frame {frame_count}) at t = {time_s:.3} s"
            ),
            Outcome::NodeSilent {
                time_s,
                waited_s,
                topic,
            } => write!(
                f,
                "node_silent: no command on {topic} for {waited_s:.1} s (wall clock) at t = {time_s:.3} s"
            ),
            Outcome::FlyAway {
                time_s,
                position_world: p,
            } => write!(
                f,
                "fly_away: left the world bounds at t = {time_s:.3} s at ({:.2}, {:.2}, {:.2}) m",
                p[0], p[1], p[2]
            ),
        }
    }
}
