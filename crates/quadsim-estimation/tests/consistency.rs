//! The EKF against a known truth (a smooth three-dimensional motion with the attitude turning on
//! every axis, the IMU fed its exact rates and specific force): its estimation errors are
//! consistent with the covariance it claims (NEES inside the 95 % χ² bounds over 50 seeds), with
//! motion capture, and with RTK GNSS + barometer + magnetometer.

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::{STANDARD_GRAVITY_M_S2, VehicleState};
use quadsim_estimation::{Ekf, EkfParams, Estimator};
use quadsim_sensors::{
    BarometerParams, MagnetometerParams, PositionSensorParams, SensorSuite, SensorSuiteParams,
};

const DT: f64 = 0.001;

fn truth(t: f64) -> (Vector3<f64>, Vector3<f64>, UnitQuaternion<f64>) {
    let w = 0.5;
    let p = Vector3::new(
        2.0 * (w * t).sin(),
        1.5 * (w * t).cos(),
        1.0 + 0.3 * (0.7 * t).sin(),
    );
    let v = Vector3::new(
        2.0 * w * (w * t).cos(),
        -1.5 * w * (w * t).sin(),
        0.3 * 0.7 * (0.7 * t).cos(),
    );
    let q = UnitQuaternion::from_euler_angles(0.1 * (t).sin(), 0.08 * (0.8 * t).cos(), 0.3 * t);
    (p, v, q)
}

/// Ensemble-average NEES of position and velocity per sampled time, over `seeds` runs.
fn nees(sensors: SensorSuiteParams, seconds: f64, seeds: u64) -> (Vec<f64>, Vec<f64>, f64) {
    let steps = (seconds / DT) as u64;
    let every = 50;
    let samples = (steps / every) as usize + 1;
    let mut nees_p = vec![0.0; samples];
    let mut nees_v = vec![0.0; samples];
    let mut sq_err = 0.0;
    let mut count = 0.0;
    for seed in 0..seeds {
        let params = SensorSuiteParams { seed, ..sensors };
        let mut suite = SensorSuite::new(&params, DT).unwrap();
        // The truth here is exactly what the IMU model integrates: no extra process noise.
        let ekf_params = EkfParams {
            seed,
            extra_accel_noise: 0.0,
            ..EkfParams::default()
        };
        let mut ekf = Ekf::new(&ekf_params, &params, DT).unwrap();
        let state = |k: u64, prev: Option<(Vector3<f64>, UnitQuaternion<f64>)>| {
            let (p, v, q) = truth(k as f64 * DT);
            let rates = prev.map_or(Vector3::zeros(), |(_, q0)| {
                (q0.inverse() * q).scaled_axis() / DT
            });
            (
                VehicleState {
                    position_world: p,
                    velocity_world: v,
                    attitude: q,
                    rates_body: rates,
                },
                rates,
            )
        };
        let (s0, _) = state(0, None);
        ekf.reset(&s0);
        let mut prev = (s0.velocity_world, s0.attitude);
        let gravity = Vector3::new(0.0, 0.0, -STANDARD_GRAVITY_M_S2);
        let mut history = Vec::with_capacity(steps as usize + 1);
        for k in 0..=steps {
            let (s, _) = state(k, Some(prev));
            let accel = if k == 0 {
                Vector3::zeros()
            } else {
                (s.velocity_world - prev.0) / DT
            };
            let f_body = prev.1.inverse_transform_vector(&(accel - gravity));
            history.push(s);
            ekf.update(&suite.step(&s, &f_body));
            prev = (s.velocity_world, s.attitude);
            if k % every == 0 {
                let e = ekf.estimate();
                let h = history[e.horizon_step as usize];
                let dp = e.position_world - h.position_world;
                let dv = e.velocity_world - h.velocity_world;
                let i = (k / every) as usize;
                nees_p[i] += (dp.transpose() * e.position_covariance.try_inverse().unwrap() * dp)
                    [0]
                    / seeds as f64;
                nees_v[i] += (dv.transpose() * e.velocity_covariance.try_inverse().unwrap() * dv)
                    [0]
                    / seeds as f64;
                let now = ekf.measurement().state.position_world - s.position_world;
                sq_err += now.norm_squared();
                count += 1.0;
            }
        }
    }
    (nees_p, nees_v, (sq_err / count).sqrt())
}

/// The two-sided 95 % interval of the mean of 50 χ²(3) draws: χ²(150) quantiles / 50.
const BOUNDS_50: (f64, f64) = (117.98 / 50.0, 185.80 / 50.0);

fn check(name: &str, series: &[f64]) {
    // From the second second on (the start is the prior's).
    let tail = &series[series.len() / 20..];
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    let inside = tail
        .iter()
        .filter(|x| (BOUNDS_50.0..=BOUNDS_50.1).contains(*x))
        .count() as f64
        / tail.len() as f64;
    eprintln!(
        "{name}: mean NEES {mean:.3}, {:.1} % of times inside [{:.2}, {:.2}]",
        inside * 100.0,
        BOUNDS_50.0,
        BOUNDS_50.1
    );
    assert!(
        (BOUNDS_50.0..=BOUNDS_50.1).contains(&mean),
        "{name}: mean NEES {mean} outside the 95 % bounds {BOUNDS_50:?}"
    );
}

#[test]
fn motion_capture_estimates_are_consistent() {
    let sensors = SensorSuiteParams {
        position: Some(PositionSensorParams::MOCAP),
        ..SensorSuiteParams::default()
    };
    let (p, v, rms) = nees(sensors, 20.0, 50);
    eprintln!(
        "mocap: RMS position error of the present estimate {:.2} mm",
        rms * 1e3
    );
    check("mocap position", &p);
    check("mocap velocity", &v);
}

#[test]
fn rtk_gnss_barometer_and_magnetometer_estimates_are_consistent() {
    let sensors = SensorSuiteParams {
        position: Some(PositionSensorParams::RTK_GNSS),
        barometer: Some(BarometerParams::PX4_SITL),
        magnetometer: Some(MagnetometerParams::PX4_SITL),
        ..SensorSuiteParams::default()
    };
    let (p, v, rms) = nees(sensors, 20.0, 50);
    eprintln!(
        "rtk: RMS position error of the present estimate {:.2} mm",
        rms * 1e3
    );
    check("rtk position", &p);
    check("rtk velocity", &v);
}
