//! A world file of quadsim's, flown by a controller written in this crate.

use quadsim::prelude::*;

/// Holds the hover thrust and damps the body rates: no position control at all.
struct RateDamper {
    hover_thrust_n: f64,
    inertia: Matrix3<f64>,
}

impl Controller for RateDamper {
    fn name(&self) -> &str {
        "rate_damper"
    }

    fn reset(&mut self, vehicle: &VehicleParams, _initial: &Measurement) {
        self.hover_thrust_n = vehicle.hover_thrust_n();
        self.inertia = vehicle.inertia_body;
    }

    fn update(&mut self, input: &ControlInput<'_>) -> Command {
        let rates = input.measurement.state.rates_body;
        Command::ThrustTorque {
            thrust_n: self.hover_thrust_n,
            torque_body: -self.inertia * (10.0 * rates),
        }
    }
}

fn hover_world() -> Scenario {
    Scenario::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../worlds/hover.toml"
    ))
    .expect("quadsim's worlds/hover.toml loads")
}

#[test]
fn hover_toml_flies_with_its_own_controller() -> Result<(), quadsim::Error> {
    let scenario = hover_world();
    let summary = scenario.simulation()?.run(&mut NullSink)?;
    assert_eq!(summary.outcome, Outcome::Completed);
    assert_eq!(summary.steps, 10_000);
    assert!(summary.final_position_error_m < 0.01, "{summary:?}");
    Ok(())
}

#[test]
fn hover_toml_flies_with_a_controller_of_this_crate() -> Result<(), quadsim::Error> {
    let scenario = hover_world();
    let controller = RateDamper {
        hover_thrust_n: 0.0,
        inertia: Matrix3::zeros(),
    };
    let mut sim = scenario.simulation_with(controller)?;
    let start = *sim.state();
    let mut rec = Recording::new();
    let summary = sim.run(&mut rec)?;
    assert_eq!(summary.outcome, Outcome::Completed);
    // Hover thrust, level and at rest: the vehicle stays where it started (only drag and the
    // motors' lag act), not where the world's reference is.
    let drift_m = (sim.state().position_world - start.position_world).norm();
    assert!(drift_m < 0.01, "drifted {drift_m} m");
    assert!(summary.final_position_error_m > 0.5, "{summary:?}");
    assert_eq!(rec.len(), 10_001);
    Ok(())
}

#[test]
fn a_broken_world_file_is_an_error_naming_it() {
    let path = std::env::temp_dir().join("quadsim-dependent-bad.toml");
    std::fs::write(&path, "[run]\nduration_s = -1.0\n").unwrap();
    let error = quadsim::Error::from(Scenario::load(&path).unwrap_err());
    let message = error.to_string();
    assert!(message.contains("quadsim-dependent-bad.toml"), "{message}");
}
