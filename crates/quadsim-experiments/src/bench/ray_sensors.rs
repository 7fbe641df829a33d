//! One render of a world's depth camera and of its lidar, timed over the poses of a flight.

use std::time::Instant;

use quadsim_core::VehicleState;
use quadsim_sim::{
    BackendKind, StepStatus, plant::DepthCamera, plant::Lidar, plant::RayScene,
    plant::RaySensorKind, stack::DepthImage, stack::LidarScan,
};
use quadsim_world::Scenario;

use super::timing::world_error;
use crate::ExperimentError;

/// The poses of a flight of `base` on model (1), one every 33 steps, up to 300 of them.
fn flown_states(base: &Scenario) -> Result<Vec<VehicleState>, ExperimentError> {
    let mut s = base.clone();
    s.set_backend(BackendKind::Model);
    let mut sim = s.simulation()?;
    let mut states = vec![*sim.state()];
    let mut step = 0u64;
    while sim.step() == StepStatus::Running && states.len() < 300 {
        step += 1;
        if step.is_multiple_of(33) {
            states.push(*sim.state());
        }
    }
    Ok(states)
}

/// The median over `states` of the fastest of `repeat` renders, µs.
fn median_render_us(
    states: &[VehicleState],
    repeat: u64,
    render: &mut dyn FnMut(&VehicleState),
) -> f64 {
    let mut times: Vec<f64> = states
        .iter()
        .map(|state| {
            (0..repeat.max(1))
                .map(|_| {
                    let start = Instant::now();
                    render(state);
                    start.elapsed().as_secs_f64() * 1e6
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

/// The median time of one render of the world's first depth camera and of its first lidar, µs,
/// over the poses of a flight (each render timed alone, the fastest of `repeat` passes kept per
/// pose): `None` for a sensor the world lacks.
pub(super) fn time_ray_sensors(
    base: &Scenario,
    repeat: u64,
) -> Result<(Option<f64>, Option<f64>), ExperimentError> {
    let plant = &base.config().plant;
    if plant.ray_sensors.is_empty() {
        return Ok((None, None));
    }
    let scene = RayScene::new(&plant.environment.obstacles).map_err(|e| world_error(base, e))?;
    let states = flown_states(base)?;
    let mut depth = None;
    let mut lidar = None;
    for sensor in &plant.ray_sensors {
        match &sensor.kind {
            RaySensorKind::DepthCamera(p) if depth.is_none() => {
                let mut camera = DepthCamera::new(p).map_err(|e| world_error(base, e))?;
                let mut image = DepthImage::new(p);
                depth = Some(median_render_us(&states, repeat, &mut |state| {
                    camera.render(&scene, state, 0.0);
                    image.read(&camera);
                }));
            }
            RaySensorKind::Lidar(p) if lidar.is_none() => {
                let mut scanner = Lidar::new(p).map_err(|e| world_error(base, e))?;
                let mut scan = LidarScan::new(p);
                lidar = Some(median_render_us(&states, repeat, &mut |state| {
                    scanner.render(&scene, state, 0.0);
                    scan.read(&scanner);
                }));
            }
            _ => {}
        }
    }
    Ok((depth, lidar))
}
