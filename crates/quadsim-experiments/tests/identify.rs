//! Identification: flights quadsim flew (the iris with drag, its motors instant, noise added to
//! the logged velocities and rates) give back the vehicle's parameters within 2 %; a hover that
//! excites nothing is refused, naming what it cannot identify.
//!
//! The flights are flown at 4 kHz: rapier holds each step's forces fixed in the world, so the
//! thrust's direction lags the body by half a step, and at 1 kHz that lag shows as a 2–3 % bias of
//! the lateral drag (0.117 for 0.12 and 0.146 for 0.15 on these flights; the model backend's RK4
//! gives 0.120 and 0.150).

use std::path::{Path, PathBuf};

use quadsim_experiments::identify::{IdentifyOptions, identify, identify_with};
use quadsim_experiments::replay::FlightLog;
use quadsim_model::{VehicleModel, parse_urdf};
use quadsim_world::Scenario;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A deterministic normal sample (xorshift and Box–Muller).
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self, sigma: f64) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        sigma * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// The iris with linear drag and instant motors, flying `trajectory` from `initial` at 100 Hz.
fn flight(dir: &Path, name: &str, initial: &str, trajectory: &str) -> (Scenario, FlightLog) {
    std::fs::create_dir_all(dir).unwrap();
    let urdf = repo().join("tests/data/iris_drag_instant.urdf");
    std::fs::copy(urdf, dir.join("iris_drag.urdf")).unwrap();
    let world = format!(
        "name = \"{name}\"\n[vehicle]\nurdf = \"iris_drag.urdf\"\nactuators = \"limited\"\n\
         [initial]\n{initial}\n[run]\nduration_s = 6.0\nphysics_rate_hz = 4000.0\n\
         control_rate_hz = 100.0\nbackend = \"rapier\"\n[trajectory]\n{trajectory}\n\
         [controller]\ntype = \"geometric\"\n"
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, world).unwrap();
    let scenario = Scenario::load(&path).unwrap();
    let log = FlightLog::fly(&scenario, 40).unwrap();
    (scenario, log)
}

fn noisy(mut log: FlightLog, noise: &mut Noise) -> FlightLog {
    for s in &mut log.states {
        for i in 0..3 {
            s.velocity_world[i] += noise.normal(1e-3);
            s.rates_body[i] += noise.normal(1e-3);
        }
    }
    log
}

#[test]
fn flights_quadsim_flew_give_back_the_vehicle_within_two_percent() {
    let dir = std::env::temp_dir().join(format!("quadsim-identify-{}", std::process::id()));
    let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
    let flights = [
        (
            "eight",
            "position = [0.0, 0.0, 1.0]\nrpy = [0.0, 0.0, 0.8]",
            "type = \"lemniscate\"\ncentre = [0.0, 0.0, 1.5]\namplitude_m = 2.0\nperiod_s = 3.0",
        ),
        (
            "circle",
            "position = [2.5, 0.5, 0.6]\nrpy = [0.1, -0.1, -1.0]",
            "type = \"circle\"\ncentre = [0.0, 0.0, 1.0]\nradius_m = 1.5\nperiod_s = 2.5",
        ),
    ];
    let mut logs = Vec::new();
    let mut scenario = None;
    for (name, initial, trajectory) in flights {
        let (s, log) = flight(&dir, name, initial, trajectory);
        logs.push(noisy(log, &mut noise));
        scenario = Some(s);
    }
    let scenario = scenario.unwrap();
    let model = scenario.model();
    let fitted = identify(model, &logs, &[]).unwrap();
    let close = |name: &str, got: f64, truth: f64| {
        let relative = (got - truth).abs() / truth.abs();
        assert!(
            relative < 0.02,
            "{name}: {got} against {truth} ({:.2} %)",
            100.0 * relative
        );
    };
    for (rotor, k) in model.rotors().iter().zip(&fitted.thrust_constants) {
        close(&rotor.name, k.value, 8.54858e-06);
    }
    let inertia = model.mass().inertia_body;
    for i in 0..3 {
        close("inertia", fitted.inertia_kg_m2[i].value, inertia[(i, i)]);
        close(
            "drag",
            fitted.drag_linear_per_s[i].value,
            [0.12, 0.15, 0.25][i],
        );
    }
    close("torque per thrust", fitted.torque_per_thrust_m.value, 0.06);
    for c in fitted.com_body_m {
        assert!(c.value.abs() < 2e-3, "{:?}", fitted.com_body_m);
    }
    assert!(!fitted.spins_reversed && !fitted.thrust_constant_shared);
    spins_reversed_and_values_held(model, &logs);
    std::fs::remove_dir_all(&dir).ok();
}

/// The same flights against the vehicle file with every spin reversed: the flights say so (the
/// torque per thrust comes back positive, the written vehicle turns its rotors as the one that
/// flew); `izz=VALUE` holds izz at the value given; and one thrust constant may be asked for.
fn spins_reversed_and_values_held(model: &VehicleModel, logs: &[FlightLog]) {
    let path = repo().join("tests/data/iris_drag_instant.urdf");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("spin=\"cw\"", "spin=\"x\"")
        .replace("spin=\"ccw\"", "spin=\"cw\"")
        .replace("spin=\"x\"", "spin=\"ccw\"");
    let reversed = parse_urdf(&text, &path).unwrap().model;
    let fitted = identify(&reversed, logs, &[]).unwrap();
    assert!(fitted.spins_reversed);
    let c_m = fitted.torque_per_thrust_m.value;
    assert!((c_m - 0.06).abs() < 0.02 * 0.06, "torque per thrust {c_m}");
    let written = parse_urdf(&fitted.vehicle_urdf(&reversed).unwrap(), &path)
        .unwrap()
        .model;
    for (a, b) in written.rotors().iter().zip(model.rotors()) {
        assert_eq!(a.spin, b.spin, "{}", a.name);
    }
    let izz = 2.0 * model.mass().inertia_body[(2, 2)];
    let held = identify(model, logs, &[&format!("izz={izz}")]).unwrap();
    assert_eq!(held.inertia_kg_m2[2].value, izz);
    assert_eq!(held.inertia_kg_m2[2].std_error, 0.0);
    let e = identify(model, logs, &["izz=-1"]).unwrap_err().to_string();
    assert!(
        e.contains("--hold izz=-1") && e.contains("allowed: a number > 0"),
        "{e}"
    ); // One thrust constant for the iris's four equal rotors, though the flights tell them apart.
    let options = IdentifyOptions {
        held: &[],
        one_thrust_constant: true,
    };
    let one = identify_with(model, logs, &options).unwrap();
    assert!(one.thrust_constant_shared);
    let k = one.thrust_constants[0].value;
    assert!((k - 8.54858e-06).abs() < 0.02 * 8.54858e-06, "{k}");
    assert!(one.thrust_constants.iter().all(|f| f.value == k));
}

#[test]
fn a_hover_that_excites_nothing_is_refused_by_name() {
    let dir = std::env::temp_dir().join(format!("quadsim-identify-hover-{}", std::process::id()));
    let (scenario, log) = flight(
        &dir,
        "still",
        "position = [0.0, 0.0, 1.0]",
        "type = \"hover\"\nposition = [0.0, 0.0, 1.0]",
    );
    let e = identify(scenario.model(), &[log], &[])
        .unwrap_err()
        .to_string();
    // At hover every rotor holds its speed (one thrust constant for all is fitted instead of one
    // each), and the vehicle never moves sideways: its drag never acts.
    assert!(
        e.contains("the flights cannot identify drag x: it never acts in them"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
