//! [`run_info`]: what a run's MCAP log says about its world.

use quadsim_mcap::{RaySensorInfo, RunInfo};
use quadsim_sim::plant::RaySensorKind;
use quadsim_world::{ObstacleConfig, Scenario};

/// Samples of the reference path drawn in the scene.
const PATH_POINTS: usize = 2000;

/// The log's description of `scenario`: metadata, obstacles, reference path, vehicle geometry.
pub fn run_info(scenario: &Scenario) -> RunInfo {
    let seeds: Vec<String> = scenario
        .obstacle_configs()
        .iter()
        .filter_map(|o| match o {
            ObstacleConfig::Scatter(s) => Some(format!("{}={}", s.name, s.seed)),
            _ => None,
        })
        .collect();
    let trajectory = scenario.trajectory();
    let duration = scenario.config().duration_s;
    let reference_path_world = (0..=PATH_POINTS)
        .map(|k| {
            let p = trajectory
                .sample(duration * k as f64 / PATH_POINTS as f64)
                .position_world;
            [p.x, p.y, p.z]
        })
        .collect();
    let com = scenario.model().mass().com_body;
    RunInfo {
        world_name: scenario.name().to_string(),
        world_path: scenario.path().display().to_string(),
        world_text: scenario.text().to_string(),
        seed: if seeds.is_empty() {
            "none".into()
        } else {
            seeds.join(",")
        },
        backend: scenario.config().plant.backend.to_string(),
        controller: scenario.controller().name().to_string(),
        vehicle: scenario.model().name.clone(),
        physics_rate_hz: scenario.config().physics_rate_hz,
        control_rate_hz: scenario.config().stack.control_rate_hz,
        duration_s: duration,
        obstacles: scenario.obstacles().to_vec(),
        reference_path_world,
        vehicle_radius_m: scenario.model().bounding_radius_m(),
        rotor_positions_body: scenario
            .model()
            .rotors()
            .iter()
            .map(|r| {
                let p = r.position_body - com;
                [p.x, p.y, p.z]
            })
            .collect(),
        range_directions_body: range_directions(scenario),
        has_estimator: scenario.config().stack.sensing.is_some(),
        ray_sensors: ray_sensors(scenario),
    }
}

/// The depth cameras and lidars of `scenario`, as the log needs them.
pub fn ray_sensors(scenario: &Scenario) -> Vec<RaySensorInfo> {
    scenario
        .config()
        .plant
        .ray_sensors
        .iter()
        .map(|s| match &s.kind {
            RaySensorKind::DepthCamera(p) => {
                let k = p.intrinsics();
                RaySensorInfo {
                    name: s.name.clone(),
                    mount: p.mount(),
                    camera: Some(k),
                    beams: k.pixels(),
                }
            }
            RaySensorKind::Lidar(p) => RaySensorInfo {
                name: s.name.clone(),
                mount: p.mount(),
                camera: None,
                beams: p.beams(),
            },
        })
        .collect()
}

/// The range finder's beams of `scenario`, unit directions in the body frame (none without one).
pub fn range_directions(scenario: &Scenario) -> Vec<[f64; 3]> {
    scenario
        .config()
        .plant
        .range_finder
        .iter()
        .flat_map(|f| f.directions_body.iter().map(|d| [d.x, d.y, d.z]))
        .collect()
}
