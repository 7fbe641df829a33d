//! Flying on real sensors: the sensor worlds over 50 seeds each (every sensor's noise, the EKF's
//! initial error and the turbulence drawn anew per seed).
//!
//! - The EKF is consistent on rapier: the mean NEES of position and velocity over 50 seeds lies
//!   inside the 95 % χ² bounds, on `hover_sensors` and on `paper_sensors`.
//! - On `paper_sensors` the funnel controller (command-filter derivatives) on the EKF's estimate
//!   keeps the *true* error inside its funnel for at least 49 of 50 seeds; the paper's dirty
//!   derivative fed raw RTK-grade noisy measurements (no estimator) does not.
//! - On `hover_sensors` the true position error stays under 3 cm RMS over 60 s.

mod common;

use quadsim::control::{DerivativeKind, FunnelController, FunnelParams};
use quadsim::sim::{
    RunSummary, Simulation, SimulationBuilder, StepStatus, stack::SensorNoise, stack::StackFaults,
};
use quadsim::world::{ControllerConfig, Scenario};

fn scenario(name: &str) -> Scenario {
    Scenario::load(common::repo().join("worlds").join(name)).unwrap()
}

fn funnel_params(s: &Scenario) -> FunnelParams {
    match s.controller_config() {
        ControllerConfig::Funnel(p) => *p,
        other => panic!("not a funnel world: {other:?}"),
    }
}

/// The world's run with every seed of its sensing and turbulence set to `seed`.
fn seeded(s: &Scenario, seed: u64) -> SimulationBuilder {
    let mut sensing = s.config().stack.sensing.expect("a sensor world");
    sensing.sensors.seed = seed;
    sensing.ekf.seed = seed;
    let turbulence = s.config().plant.turbulence.map(|mut t| {
        t.seed = seed;
        t
    });
    s.builder().sensing(Some(sensing)).turbulence(turbulence)
}

/// Flies `sim` to its end; the summary and the number of steps at which the *true* error was
/// outside the funnel `params` describes.
fn fly(mut sim: Simulation, params: &FunnelParams) -> (RunSummary, u64) {
    let funnels = params.boundaries().unwrap();
    let mut outside = 0;
    loop {
        let status = sim.step();
        let e = sim.state().position_world - sim.reference().position_world;
        if FunnelParams::outside(&funnels, &e, sim.time_s()) {
            outside += 1;
        }
        if status != StepStatus::Running {
            break;
        }
    }
    (sim.summary(0.0), outside)
}

/// `f(seed)` for seeds `0..n`, on two threads.
fn over_seeds<T: Send>(n: u64, f: impl Fn(u64) -> T + Sync) -> Vec<T> {
    let f = &f;
    std::thread::scope(|scope| {
        let odd = scope.spawn(move || (1..n).step_by(2).map(f).collect::<Vec<_>>());
        let even: Vec<T> = (0..n).step_by(2).map(f).collect();
        let odd = odd.join().unwrap();
        let mut out = Vec::with_capacity(n as usize);
        let (mut e, mut o) = (even.into_iter(), odd.into_iter());
        for k in 0..n {
            out.push(if k % 2 == 0 { e.next() } else { o.next() }.unwrap());
        }
        out
    })
}

/// The two-sided 95 % interval of the mean of 50 χ²(3) variables: χ²(150)'s 2.5 % and 97.5 %
/// quantiles over 50.
const NEES_BOUNDS_50: (f64, f64) = (117.98 / 50.0, 185.80 / 50.0);

fn check_consistency(world: &str, runs: &[(RunSummary, u64)]) {
    let n = runs.len() as f64;
    let est = |f: &dyn Fn(&quadsim::sim::stack::EstimationSummary) -> f64| {
        runs.iter()
            .map(|(s, _)| f(s.estimation.as_ref().unwrap()))
            .sum::<f64>()
            / n
    };
    let (p, v) = (
        est(&|e| e.mean_nees_position),
        est(&|e| e.mean_nees_velocity),
    );
    let rms = (est(&|e| e.rms_position_error_m.powi(2))).sqrt();
    eprintln!(
        "{world}: over {n} seeds mean NEES position {p:.3}, velocity {v:.3} (95 % bounds {:.2}–{:.2}); RMS position estimation error {:.1} mm",
        NEES_BOUNDS_50.0,
        NEES_BOUNDS_50.1,
        rms * 1e3
    );
    for (name, x) in [("position", p), ("velocity", v)] {
        assert!(
            (NEES_BOUNDS_50.0..=NEES_BOUNDS_50.1).contains(&x),
            "{world}: mean NEES of {name} {x} outside {NEES_BOUNDS_50:?}"
        );
    }
}

#[test]
fn paper_sensors_holds_the_true_funnel_on_the_ekf_and_its_estimates_are_consistent() {
    let s = scenario("paper_sensors.toml");
    let params = funnel_params(&s);
    assert_eq!(params.derivative, DerivativeKind::CommandFilter);
    let runs = over_seeds(50, |seed| fly(seeded(&s, seed).build().unwrap(), &params));
    let held = runs
        .iter()
        .filter(|(summary, outside)| summary.outcome.is_completed() && *outside == 0)
        .count();
    let worst = runs
        .iter()
        .map(|(r, _)| r.max_position_error_m)
        .fold(0.0, f64::max);
    eprintln!(
        "paper_sensors: the true error stayed inside the funnel for {held} of 50 seeds; worst |p − r| {worst:.3} m"
    );
    assert!(
        held >= 49,
        "the true funnel held for only {held} of 50 seeds"
    );
    check_consistency("paper_sensors", &runs);
}

#[test]
fn the_papers_dirty_derivative_on_raw_rtk_grade_measurements_loses_the_funnel() {
    let s = scenario("paper_sensors.toml");
    let params = FunnelParams {
        derivative: DerivativeKind::Dirty,
        ..funnel_params(&s)
    };
    // What the controller would see without an estimator: RTK GNSS's 2 cm of position noise and
    // 5 cm/s of velocity noise, attitude within 5 mrad and the gyroscope's own white noise at
    // 1 kHz (3.39e-4 rad/s/√Hz × √1000 Hz), fresh at every control update.
    let raw = |seed: u64| SensorNoise {
        position_std_m: 0.02,
        velocity_std_m_s: 0.05,
        attitude_std_rad: 0.005,
        rates_std_rad_s: 0.0107,
        rates_bias_walk_rad_s: 0.0,
        seed,
    };
    let runs = over_seeds(6, |seed| {
        let sim = s
            .builder()
            .sensing(None)
            .controller(FunnelController::new(params).unwrap())
            .stack_faults(StackFaults {
                noise: Some(raw(seed)),
                ..StackFaults::default()
            })
            .build()
            .unwrap();
        fly(sim, &params)
    });
    for (summary, outside) in &runs {
        eprintln!(
            "raw + dirty: {} after {:.2} s, {outside} steps outside the funnel, {} saturated",
            summary.outcome, summary.sim_time_s, summary.saturated_steps
        );
    }
    let lost = runs
        .iter()
        .filter(|(summary, outside)| !summary.outcome.is_completed() || *outside > 0)
        .count();
    assert_eq!(
        lost,
        runs.len(),
        "the dirty derivative held on raw measurements"
    );
}

#[test]
fn hover_sensors_holds_the_hover_within_3_cm_rms_and_its_estimates_are_consistent() {
    let s = scenario("hover_sensors.toml");
    let params = funnel_params(&s);
    let runs = over_seeds(50, |seed| fly(seeded(&s, seed).build().unwrap(), &params));
    let worst = runs
        .iter()
        .map(|(r, _)| r.rms_position_error_m)
        .fold(0.0, f64::max);
    eprintln!(
        "hover_sensors: worst RMS true position error over 50 seeds {:.2} mm",
        worst * 1e3
    );
    for (r, outside) in &runs {
        assert!(r.outcome.is_completed() && *outside == 0, "{r:?}");
        assert!(r.rms_position_error_m < 0.03, "{r:?}");
    }
    check_consistency("hover_sensors", &runs);
}

#[test]
fn forest_sensors_threads_the_forest_on_the_ekf_without_contact() {
    let s = scenario("forest_sensors.toml");
    assert!(s.clearance(0.01).unwrap().certified(), "certified");
    let params = funnel_params(&s);
    let (summary, outside) = fly(s.simulation().unwrap(), &params);
    eprintln!(
        "forest_sensors: {} rms {:.1} mm, {outside} steps outside the funnel",
        summary.outcome,
        summary.rms_position_error_m * 1e3
    );
    assert!(summary.outcome.is_completed(), "{summary:?}");
    assert_eq!(outside, 0);
}
