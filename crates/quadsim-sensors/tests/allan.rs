//! The IMU's noise read back the way a datasheet is written: the Allan deviation of a simulated
//! static gyroscope and accelerometer gives the configured white-noise density on its −½ slope
//! (read at τ = 1 s) and the bias random walk on its +½ slope (read at τ = 3 s), within 10 %.

use nalgebra::Vector3;
use quadsim_sensors::{Imu, ImuParams, allan_deviation};

/// Readings of a static IMU (zero rates, zero specific force): per axis, gyroscope then
/// accelerometer.
fn static_readings(params: &ImuParams, dt_s: f64, n: usize) -> [Vec<f64>; 6] {
    let mut imu = Imu::new(params, dt_s).unwrap();
    let mut out: [Vec<f64>; 6] = std::array::from_fn(|_| Vec::with_capacity(n));
    for _ in 0..n {
        let r = imu.sample(&Vector3::zeros(), &Vector3::zeros());
        for i in 0..3 {
            out[i].push(r.rates_body[i]);
            out[3 + i].push(r.specific_force_body[i]);
        }
    }
    out
}

/// The Allan deviation at `tau_s` pooled over three axes (the root of the mean variance), and
/// the log-log slope between `tau_s` and `2 tau_s`.
fn pooled(axes: &[Vec<f64>], dt_s: f64, tau_s: f64) -> (f64, f64) {
    let at = |tau: f64| {
        let v: f64 = axes
            .iter()
            .map(|a| allan_deviation(a, dt_s, tau).unwrap().powi(2))
            .sum::<f64>()
            / axes.len() as f64;
        v.sqrt()
    };
    let (a, b) = (at(tau_s), at(2.0 * tau_s));
    (a, (b / a).ln() / 2f64.ln())
}

fn within(got: f64, want: f64, tolerance: f64) -> bool {
    (got / want - 1.0).abs() < tolerance
}

#[test]
fn white_noise_density_is_read_on_the_minus_half_slope() {
    let params = ImuParams {
        seed: 7,
        ..ImuParams::ADIS16448
    };
    // 2 000 s at 100 Hz. The accelerometer's walk crosses its white noise near τ = 1 s
    // (√3 N / K), so the −½ line is read where it is a line: at τ = 0.05 s, and extrapolated to
    // τ = 1 s (σ(τ) √τ), as on a datasheet's plot.
    let dt = 0.01;
    let r = static_readings(&params, dt, 200_000);
    for (axes, noise, tau, what) in [
        (&r[..3], params.gyroscope, 0.05, "gyroscope"),
        (&r[3..], params.accelerometer, 0.05, "accelerometer"),
    ] {
        let (sigma, slope) = pooled(axes, dt, tau);
        let density = sigma * tau.sqrt();
        println!(
            "{what}: N = {density:.3e} (configured {:.3e}), slope {slope:.3}",
            noise.noise_density
        );
        assert!(
            (slope + 0.5).abs() < 0.05,
            "{what}: slope {slope} at τ = {tau} s"
        );
        assert!(
            within(density, noise.noise_density, 0.10),
            "{what}: N = {density} against {}",
            noise.noise_density
        );
    }
    // The gyroscope's −½ line runs through τ = 1 s itself: read there directly.
    let (sigma, slope) = pooled(&r[..3], dt, 1.0);
    assert!((slope + 0.5).abs() < 0.1, "gyroscope slope {slope} at 1 s");
    assert!(
        within(sigma, params.gyroscope.noise_density, 0.10),
        "{sigma}"
    );
}

#[test]
fn bias_random_walk_is_read_on_the_plus_half_slope() {
    let params = ImuParams {
        seed: 11,
        ..ImuParams::ADIS16448
    };
    // 200 000 s at 10 Hz; the +½ line read at τ = 500 s (far above both crossovers, 15 s for the
    // gyroscope, 1.2 s for the accelerometer) and extrapolated to τ = 3 s: K = σ(τ) / √(τ/3).
    let dt = 0.1;
    let r = static_readings(&params, dt, 2_000_000);
    for (axes, noise, what) in [
        (&r[..3], params.gyroscope, "gyroscope"),
        (&r[3..], params.accelerometer, "accelerometer"),
    ] {
        let tau = 500.0;
        let (sigma, slope) = pooled(axes, dt, tau);
        let walk = sigma / (tau / 3.0f64).sqrt();
        println!(
            "{what}: K = {walk:.3e} (configured {:.3e}), slope {slope:.3}",
            noise.bias_random_walk
        );
        assert!(
            (slope - 0.5).abs() < 0.1,
            "{what}: slope {slope} at τ = {tau} s"
        );
        assert!(
            within(walk, noise.bias_random_walk, 0.10),
            "{what}: K = {walk} against {}",
            noise.bias_random_walk
        );
    }
}

#[test]
fn saturation_turn_on_bias_seeds_and_bad_parameters() {
    let mut params = ImuParams::ADIS16448;
    params.gyroscope.range = 1.0;
    let mut imu = Imu::new(&params, 0.001).unwrap();
    let r = imu.sample(&Vector3::new(5.0, -5.0, 0.5), &Vector3::new(0.0, 0.0, 9.81));
    assert_eq!((r.rates_body.x, r.rates_body.y), (1.0, -1.0));
    assert!((r.rates_body.z - 0.5).abs() < 0.1);
    // Same seed, same readings; another seed, other turn-on biases.
    let a = Imu::new(&ImuParams::ADIS16448, 0.001).unwrap().biases();
    let b = Imu::new(&ImuParams::ADIS16448, 0.001).unwrap().biases();
    let c = Imu::new(
        &ImuParams {
            seed: 1,
            ..ImuParams::ADIS16448
        },
        0.001,
    )
    .unwrap()
    .biases();
    assert_eq!(a, b);
    assert_ne!(a, c);
    // Turn-on biases of many IMUs have the configured spread.
    let spread: f64 = (0..2000u64)
        .map(|seed| {
            let p = ImuParams {
                seed,
                ..ImuParams::ADIS16448
            };
            Imu::new(&p, 0.001).unwrap().biases().1.x.powi(2)
        })
        .sum::<f64>()
        / 2000.0;
    assert!(within(
        spread.sqrt(),
        ImuParams::ADIS16448.accelerometer.turn_on_bias_sigma,
        0.1
    ));
    for (mutate, field) in [
        (
            Box::new(|p: &mut ImuParams| p.gyroscope.noise_density = -1.0)
                as Box<dyn Fn(&mut ImuParams)>,
            "gyroscope.noise_density",
        ),
        (
            Box::new(|p: &mut ImuParams| p.accelerometer.bias_random_walk = f64::NAN),
            "accelerometer.bias_random_walk",
        ),
        (
            Box::new(|p: &mut ImuParams| p.accelerometer.range = 0.0),
            "accelerometer.range",
        ),
    ] {
        let mut p = ImuParams::ADIS16448;
        mutate(&mut p);
        let e = Imu::new(&p, 0.001).unwrap_err();
        assert_eq!(e.field, field);
        assert!(e.to_string().contains("allowed"), "{e}");
    }
    assert_eq!(
        Imu::new(&ImuParams::ADIS16448, 0.0).unwrap_err().field,
        "dt_s"
    );
}
