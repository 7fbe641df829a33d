//! Tests of the minimum-jerk waypoint trajectory.
use super::*;

fn course() -> Vec<Vector3<f64>> {
    vec![
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::new(4.0, 1.0, 2.0),
        Vector3::new(6.0, 5.0, 1.5),
        Vector3::new(2.0, 7.0, 3.0),
        Vector3::new(-1.0, 3.0, 1.0),
    ]
}

#[test]
fn passes_through_every_waypoint_at_its_time() {
    let times = vec![0.0, 3.0, 5.5, 9.0, 12.0];
    let w = Waypoints::new(&course(), &Timing::Times(times.clone()), 0.0).unwrap();
    for (p, t) in course().iter().zip(&times) {
        assert!((w.sample(*t).position_world - p).norm() < 1e-9, "{t}");
    }
    assert!(w.sample(0.0).velocity_world.norm() < 1e-12);
    assert!(w.sample(12.0).velocity_world.norm() < 1e-9);
}

#[test]
fn position_velocity_and_acceleration_are_continuous_at_every_waypoint() {
    let w = Waypoints::new(
        &course(),
        &Timing::Times(vec![0.0, 3.0, 5.5, 9.0, 12.0]),
        0.0,
    )
    .unwrap();
    for t in w.waypoint_times_s() {
        let (a, b) = (w.sample(t - 1e-9), w.sample(t + 1e-9));
        assert!(
            (a.position_world - b.position_world).norm() < 1e-7,
            "p at {t}"
        );
        assert!(
            (a.velocity_world - b.velocity_world).norm() < 1e-6,
            "v at {t}"
        );
        assert!(
            (a.acceleration_world - b.acceleration_world).norm() < 1e-5,
            "a at {t}"
        );
    }
}

#[test]
fn derivatives_are_consistent_inside_segments() {
    let w = Waypoints::new(&course(), &Timing::MaxSpeed(2.0), 0.0).unwrap();
    let h = 1e-6;
    for k in 1..40 {
        let t = w.end_s() * k as f64 / 40.0;
        let d = |f: fn(&FlatOutput) -> Vector3<f64>| {
            (f(&w.sample(t + h)) - f(&w.sample(t - h))) / (2.0 * h)
        };
        let s = w.sample(t);
        assert!((d(|o| o.position_world) - s.velocity_world).norm() < 1e-5);
        assert!((d(|o| o.velocity_world) - s.acceleration_world).norm() < 1e-4);
    }
}

#[test]
fn the_speed_limit_holds() {
    let w = Waypoints::new(&course(), &Timing::MaxSpeed(1.5), 0.0).unwrap();
    let peak = w.peak_speed();
    assert!(peak <= 1.5 * (1.0 + 1e-6) && peak > 1.0, "{peak}");
    // Against dense sampling (every 0.1 ms) of the trajectory itself.
    let steps = ((w.end_s() - w.start_s()) / 1e-4) as usize;
    let dense = (0..=steps)
        .map(|k| {
            w.sample(w.start_s() + k as f64 * 1e-4)
                .velocity_world
                .norm()
        })
        .fold(0.0, f64::max);
    assert!(dense <= 1.5 * (1.0 + 1e-6), "{dense}");
    assert!((dense - peak).abs() < 1e-9, "{dense} vs {peak}");
}

#[test]
fn the_speed_limit_costs_the_same_for_a_far_waypoint() {
    // Found by fuzzing: a waypoint 1.2 km away made the limit search sample 10⁶ points.
    let far = vec![
        Vector3::new(0.0, 0.0, 1.5),
        Vector3::new(1200.0, 4.0, 3.0),
        Vector3::new(1.0e6, 0.0, 3.0),
    ];
    let started = std::time::Instant::now();
    let w = Waypoints::new(&far, &Timing::MaxSpeed(2.0), 0.0).unwrap();
    assert!(w.peak_speed() <= 2.0 * (1.0 + 1e-6));
    assert!(started.elapsed() < std::time::Duration::from_millis(200));
}

#[test]
fn interior_velocities_minimise_jerk() {
    // Perturbing the optimum's interior velocity increases the cost.
    let pts = course();
    let times = vec![0.0, 3.0, 5.5, 9.0, 12.0];
    let w = Waypoints::new(&pts, &Timing::Times(times.clone()), 0.0).unwrap();
    let total = |w: &Waypoints| -> f64 {
        w.segments
            .iter()
            .map(|s| {
                (0..3)
                    .map(|axis| {
                        let c: [f64; 6] = std::array::from_fn(|k| s.coefficients[k][axis]);
                        jerk_cost(&c, s.duration_s)
                    })
                    .sum::<f64>()
            })
            .sum()
    };
    let best = total(&w);
    let mut other = w.clone();
    let v = other.sample(3.0).velocity_world + Vector3::new(0.1, 0.0, 0.0);
    let a = other.sample(3.0).acceleration_world;
    let s0 = &w.segments[0];
    let c = quintic(pts[0].x, 0.0, 0.0, pts[1].x, v.x, a.x, s0.duration_s);
    let s1 = &w.segments[1];
    let p2v = w.sample(5.5).velocity_world.x;
    let p2a = w.sample(5.5).acceleration_world.x;
    let c1 = quintic(pts[1].x, v.x, a.x, pts[2].x, p2v, p2a, s1.duration_s);
    for k in 0..6 {
        other.segments[0].coefficients[k].x = c[k];
        other.segments[1].coefficients[k].x = c1[k];
    }
    assert!(total(&other) > best);
}

#[test]
fn rejects_bad_input() {
    assert!(Waypoints::new(&course()[..1], &Timing::MaxSpeed(1.0), 0.0).is_err());
    assert!(Waypoints::new(&course(), &Timing::Times(vec![0.0, 1.0]), 0.0).is_err());
    assert!(
        Waypoints::new(
            &course(),
            &Timing::Times(vec![0.0, 1.0, 1.0, 2.0, 3.0]),
            0.0
        )
        .is_err()
    );
    assert!(Waypoints::new(&course(), &Timing::MaxSpeed(0.0), 0.0).is_err());
    let same = vec![Vector3::zeros(), Vector3::zeros()];
    assert!(Waypoints::new(&same, &Timing::MaxSpeed(1.0), 0.0).is_err());
}
