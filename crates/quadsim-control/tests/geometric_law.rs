//! The geometric controller's command in closed form: at hover, for a position error below and
//! beyond the tilt limit, with drag feed-forward, and its integral term clamped and reset.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use quadsim_control::{GeometricController, GeometricGains};
use quadsim_core::telemetry_keys as key;
use quadsim_core::{
    AppliedInput, Command, ControlInput, Controller, FlatOutput, Measurement, Telemetry,
    VehicleParams, VehicleState,
};

const G: f64 = 9.81;

fn vehicle() -> VehicleParams {
    let mut v =
        VehicleParams::rigid_body(2.0, Matrix3::from_diagonal(&Vector3::new(0.04, 0.05, 0.08)));
    v.gravity_m_s2 = G;
    v
}

fn command(
    c: &mut GeometricController,
    state: VehicleState,
    r: &FlatOutput,
) -> (f64, Vector3<f64>) {
    let m = Measurement::new(0.0, state);
    match c.update(&ControlInput {
        dt_s: 0.01,
        measurement: &m,
        reference: r,
        applied: &AppliedInput::zero(4),
    }) {
        Command::ThrustTorque {
            thrust_n,
            torque_body,
        } => (thrust_n, torque_body),
        other => panic!("{other:?}"),
    }
}

fn controller(gains: GeometricGains, v: &VehicleParams) -> GeometricController {
    let mut c = GeometricController::new(gains).unwrap();
    c.reset(
        v,
        &Measurement::new(0.0, VehicleState::at_rest(Vector3::zeros())),
    );
    c
}

fn close(a: Vector3<f64>, b: Vector3<f64>) -> bool {
    (a - b).norm() < 1e-12
}

#[test]
fn at_hover_the_thrust_carries_the_weight_and_no_torque_is_asked() {
    let v = vehicle();
    let mut c = controller(GeometricGains::default(), &v);
    let r = FlatOutput::stationary(Vector3::new(1.0, 2.0, 3.0), 0.0);
    let (thrust, torque) = command(&mut c, VehicleState::at_rest(r.position_world), &r);
    assert!((thrust - 2.0 * G).abs() < 1e-12);
    assert!(close(torque, Vector3::zeros()), "{torque:?}");
    // Yawing at the reference's yaw rate: still nothing to correct (Ω × JΩ = 0 about z).
    let mut spin = r;
    spin.yaw_rate_rad_s = 0.7;
    let mut s = VehicleState::at_rest(r.position_world);
    s.rates_body = Vector3::new(0.0, 0.0, 0.7);
    let (_, torque) = command(&mut c, s, &spin);
    assert!(close(torque, Vector3::zeros()), "{torque:?}");
}

#[test]
fn a_position_error_tilts_the_vehicle_back_up_to_the_tilt_limit() {
    let v = vehicle();
    let gains = GeometricGains::default();
    let r = FlatOutput::stationary(Vector3::zeros(), 0.0);
    // 1 m ahead in x: a_d = (−k_x, 0, g); a level vehicle pitches back: e_R,y = −b₃,x.
    let mut c = controller(gains, &v);
    let (thrust, torque) = command(
        &mut c,
        VehicleState::at_rest(Vector3::new(1.0, 0.0, 0.0)),
        &r,
    );
    let a_d = Vector3::new(-gains.position, 0.0, G);
    let b3 = a_d.normalize();
    assert!(
        (thrust - 2.0 * a_d.z).abs() < 1e-12,
        "the level body's z axis takes a_d,z"
    );
    let expected = Vector3::new(0.0, -0.05 * gains.attitude * (-b3.x), 0.0);
    assert!(close(torque, expected), "{torque:?} vs {expected:?}");
    // 3 m ahead: the horizontal demand exceeds g·tan(max_tilt): the tilt is the limit.
    let (_, torque) = command(
        &mut c,
        VehicleState::at_rest(Vector3::new(3.0, 0.0, 0.0)),
        &r,
    );
    let expected = Vector3::new(0.0, -0.05 * gains.attitude * gains.max_tilt_rad.sin(), 0.0);
    assert!(close(torque, expected), "{torque:?} vs {expected:?}");
    // Reported under the shared names.
    let mut t = Telemetry::new();
    c.telemetry(&mut t);
    assert_eq!(t.get(key::POSITION_ERROR_M[0]), Some(3.0));
    assert!((t.get(key::TORQUE_COMMAND_NM[1]).unwrap() - expected.y).abs() < 1e-12);
    assert_eq!(c.name(), "geometric");
}

#[test]
fn drag_is_fed_forward_and_a_tilted_body_is_corrected_about_the_right_axis() {
    let mut v = vehicle();
    v.linear_drag_per_s = Vector3::new(0.0, 0.0, 0.5);
    let mut c = controller(GeometricGains::default(), &v);
    // Climbing at the reference's 1 m/s: drag 0.5 m/s² more to carry.
    let mut r = FlatOutput::stationary(Vector3::zeros(), 0.0);
    r.velocity_world = Vector3::new(0.0, 0.0, 1.0);
    let mut s = VehicleState::at_rest(Vector3::zeros());
    s.velocity_world = r.velocity_world;
    let (thrust, _) = command(&mut c, s, &r);
    assert!((thrust - 2.0 * (G + 0.5)).abs() < 1e-12);
    // Rolled 0.2 rad at the reference: a negative roll torque, thrust along the tilted axis.
    let mut c = controller(GeometricGains::default(), &vehicle());
    let r = FlatOutput::stationary(Vector3::zeros(), 0.0);
    let mut s = VehicleState::at_rest(Vector3::zeros());
    s.attitude = UnitQuaternion::from_euler_angles(0.2, 0.0, 0.0);
    let (thrust, torque) = command(&mut c, s, &r);
    assert!((thrust - 2.0 * G * 0.2f64.cos()).abs() < 1e-12);
    let gains = GeometricGains::default();
    let expected = Vector3::new(-0.04 * gains.attitude * 0.2f64.sin(), 0.0, 0.0);
    assert!(close(torque, expected), "{torque:?} vs {expected:?}");
}

#[test]
fn the_integral_is_clamped_and_forgotten_at_reset() {
    let v = vehicle();
    let gains = GeometricGains {
        integral: 2.0,
        ..GeometricGains::default()
    };
    let mut c = controller(gains, &v);
    let r = FlatOutput::stationary(Vector3::zeros(), 0.0);
    // 0.1 m below for 100 updates of 10 ms: ∫e = −0.1 m·s, under the 0.5 limit.
    let below = VehicleState::at_rest(Vector3::new(0.0, 0.0, -0.1));
    let mut thrust = 0.0;
    for _ in 0..100 {
        thrust = command(&mut c, below, &r).0;
    }
    let expected = 2.0 * (G + gains.position * 0.1 + 2.0 * 0.1);
    assert!((thrust - expected).abs() < 1e-9, "{thrust} vs {expected}");
    // 1000 more: clamped at 0.5 m·s.
    for _ in 0..1000 {
        thrust = command(&mut c, below, &r).0;
    }
    let expected = 2.0 * (G + gains.position * 0.1 + 2.0 * 0.5);
    assert!((thrust - expected).abs() < 1e-9, "{thrust} vs {expected}");
    c.reset(&v, &Measurement::new(0.0, below));
    let thrust = command(&mut c, below, &r).0;
    let expected = 2.0 * (G + gains.position * 0.1 + 2.0 * 0.001);
    assert!(
        (thrust - expected).abs() < 1e-9,
        "after reset: {thrust} vs {expected}"
    );
}
