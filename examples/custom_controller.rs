//! A PD controller written from scratch, flown in `worlds/hover.toml` in place of the world's
//! own controller: position PD to a desired acceleration, collective thrust along the body z
//! axis, and an attitude PD on the rotation that tilts the body onto the desired thrust axis.
//!
//! `cargo run --release --example custom_controller`

use quadsim::prelude::*;

/// Cascaded PD: position and velocity gains (1/s², 1/s), attitude and rate gains (1/s², 1/s).
struct Pd {
    kp: f64,
    kd: f64,
    k_attitude: f64,
    k_rate: f64,
    params: Option<VehicleParams>,
}

impl Controller for Pd {
    fn name(&self) -> &str {
        "pd"
    }

    fn reset(&mut self, vehicle: &VehicleParams, _initial: &Measurement) {
        self.params = Some(vehicle.clone());
    }

    fn update(&mut self, input: &ControlInput<'_>) -> Command {
        let vehicle = self.params.as_ref().expect("reset before the first update");
        let s = &input.measurement.state;
        let r = input.reference;
        // Desired acceleration (world frame), gravity compensated.
        let acceleration_world = self.kp * (r.position_world - s.position_world)
            + self.kd * (r.velocity_world - s.velocity_world)
            + r.acceleration_world
            + Vector3::new(0.0, 0.0, vehicle.gravity_m_s2);
        let body_z_world = s.attitude * Vector3::z();
        let thrust_n = vehicle.mass_kg * acceleration_world.dot(&body_z_world);
        // The rotation from the body's z axis onto the desired one, then the reference yaw.
        let desired_z = acceleration_world.normalize();
        let tilt = UnitQuaternion::rotation_between(&Vector3::z(), &desired_z)
            .unwrap_or_else(UnitQuaternion::identity);
        let desired = tilt * UnitQuaternion::from_euler_angles(0.0, 0.0, r.yaw_rad);
        let error_body = (s.attitude.inverse() * desired).scaled_axis();
        let angular_acceleration_body = self.k_attitude * error_body - self.k_rate * s.rates_body;
        let torque_body = vehicle.inertia_body * angular_acceleration_body
            + s.rates_body.cross(&(vehicle.inertia_body * s.rates_body));
        Command::ThrustTorque {
            thrust_n,
            torque_body,
        }
    }
}

fn main() -> Result<(), quadsim::Error> {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/hover.toml");
    let scenario = Scenario::load(world)?;
    let pd = Pd {
        kp: 4.0,
        kd: 3.0,
        k_attitude: 100.0,
        k_rate: 20.0,
        params: None,
    };
    let mut sim = scenario.simulation_with(pd)?;
    let mut recording = Recording::new();
    let summary = sim.run(&mut recording)?;
    let target = Vector3::new(0.0, 0.0, 1.0);
    let final_error_m = (sim.state().position_world - target).norm();
    println!(
        "{}: flown by `pd` on {}: {} after {} s; final error {:.2} mm, max {:.3} m",
        scenario.name(),
        scenario.config().plant.backend,
        summary.outcome,
        summary.sim_time_s,
        final_error_m * 1e3,
        summary.max_position_error_m
    );
    // Well damped: after 3 s the vehicle stays within 1 cm of the target.
    let worst_after_3_s_m = recording
        .time_s
        .iter()
        .zip(recording.position_error_world())
        .filter(|(t, _)| **t >= 3.0)
        .map(|(_, e)| e.norm())
        .fold(0.0, f64::max);
    println!("worst error after 3 s: {:.2} mm", worst_after_3_s_m * 1e3);
    assert_eq!(summary.outcome, Outcome::Completed);
    assert!(final_error_m < 0.005, "final error {final_error_m} m");
    assert!(worst_after_3_s_m < 0.01, "{worst_after_3_s_m} m");
    assert_eq!(recording.len(), 10_001);
    println!("checked: completed, within 1 cm from 3 s on, final error < 5 mm, 10 001 records");
    Ok(())
}
