//! quadsim's frames (ROS REP 103: world east-north-up, body forward-left-up) against the
//! aerospace frames flight firmware uses (earth north-east-down, body forward-right-down).
//!
//! Both changes of frame are proper rotations by half a turn, so each map is its own inverse:
//! `enu_from_ned(ned_from_enu(v)) == v` exactly (only signs and the order of components change).
//! The attitude, a body-to-world rotation, changes on both sides:
//! `q_ned_frd = q_ned_enu · q_enu_flu · q_flu_frd`.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// A world-frame vector (position, velocity, acceleration) from east-north-up to
/// north-east-down: `(e, n, u) → (n, e, −u)`.
pub fn ned_from_enu(v_enu: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v_enu.y, v_enu.x, -v_enu.z)
}

/// A world-frame vector from north-east-down to east-north-up: `(n, e, d) → (e, n, −d)`.
pub fn enu_from_ned(v_ned: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v_ned.y, v_ned.x, -v_ned.z)
}

/// A body-frame vector (body rates, specific force, torque) from forward-left-up to
/// forward-right-down: `(f, l, u) → (f, −l, −u)`.
pub fn frd_from_flu(v_flu: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v_flu.x, -v_flu.y, -v_flu.z)
}

/// A body-frame vector from forward-right-down to forward-left-up: `(f, r, d) → (f, −r, −d)`.
pub fn flu_from_frd(v_frd: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v_frd.x, -v_frd.y, -v_frd.z)
}

/// The rotation taking east-north-up coordinates to north-east-down ones: half a turn about
/// `(1, 1, 0)/√2` (the quaternion `(0, 1/√2, 1/√2, 0)`).
fn ned_from_enu_rotation() -> UnitQuaternion<f64> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    UnitQuaternion::new_unchecked(Quaternion::new(0.0, s, s, 0.0))
}

/// The rotation taking forward-right-down coordinates to forward-left-up ones: half a turn
/// about the forward axis (the quaternion `(0, 1, 0, 0)`).
fn flu_from_frd_rotation() -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(0.0, 1.0, 0.0, 0.0))
}

/// A body-to-world attitude in quadsim's frames (FLU body to ENU world) as the firmware's
/// (FRD body to NED earth). The sign of the result is chosen with `w ≥ 0`.
pub fn attitude_ned_frd_from_enu_flu(
    attitude_enu_flu: &UnitQuaternion<f64>,
) -> UnitQuaternion<f64> {
    canonical(ned_from_enu_rotation() * attitude_enu_flu * flu_from_frd_rotation())
}

/// A body-to-earth attitude in the firmware's frames (FRD body to NED earth) as quadsim's (FLU
/// body to ENU world). The sign of the result is chosen with `w ≥ 0`.
pub fn attitude_enu_flu_from_ned_frd(
    attitude_ned_frd: &UnitQuaternion<f64>,
) -> UnitQuaternion<f64> {
    canonical(
        ned_from_enu_rotation().inverse() * attitude_ned_frd * flu_from_frd_rotation().inverse(),
    )
}

/// `q` or `−q` (the same rotation), whichever has `w ≥ 0`.
fn canonical(q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    if q.w < 0.0 {
        UnitQuaternion::new_unchecked(-q.into_inner())
    } else {
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples() -> Vec<Vector3<f64>> {
        vec![
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(-0.3, 0.7, -9.81),
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1e-9, -4e5, 2.5),
        ]
    }

    #[test]
    fn world_vectors_go_both_ways_exactly() {
        for v in samples() {
            assert_eq!(enu_from_ned(&ned_from_enu(&v)), v);
            assert_eq!(ned_from_enu(&enu_from_ned(&v)), v);
        }
        // East is the firmware's second axis, north its first, up its negative third.
        assert_eq!(ned_from_enu(&Vector3::x()), Vector3::y());
        assert_eq!(ned_from_enu(&Vector3::y()), Vector3::x());
        assert_eq!(ned_from_enu(&Vector3::z()), -Vector3::z());
    }

    #[test]
    fn body_vectors_go_both_ways_exactly() {
        for v in samples() {
            assert_eq!(flu_from_frd(&frd_from_flu(&v)), v);
            assert_eq!(frd_from_flu(&flu_from_frd(&v)), v);
        }
        // At rest an accelerometer reads +g up in FLU: −g along FRD's down axis.
        let at_rest_flu = Vector3::new(0.0, 0.0, 9.81);
        assert_eq!(frd_from_flu(&at_rest_flu), Vector3::new(0.0, 0.0, -9.81));
    }

    #[test]
    fn the_vector_maps_are_the_rotations_the_attitude_map_uses() {
        for v in samples() {
            assert!(
                (ned_from_enu_rotation() * v - ned_from_enu(&v)).norm() < 1e-9 * (1.0 + v.norm())
            );
            assert!(
                (flu_from_frd_rotation() * v - flu_from_frd(&v)).norm() < 1e-9 * (1.0 + v.norm())
            );
        }
    }

    #[test]
    fn attitudes_go_both_ways() {
        for (r, p, y) in [
            (0.0, 0.0, 0.0),
            (0.4, 0.3, 0.2),
            (-1.2, 0.8, -2.9),
            (3.0, -1.4, 1.0),
        ] {
            let q = UnitQuaternion::from_euler_angles(r, p, y);
            let back = attitude_enu_flu_from_ned_frd(&attitude_ned_frd_from_enu_flu(&q));
            assert!(back.angle_to(&q) < 1e-12, "{r} {p} {y}");
        }
    }

    #[test]
    fn an_attitude_maps_body_vectors_as_the_frames_do() {
        // A body vector taken to the world in quadsim's frames, then to NED, equals the same
        // vector taken to FRD and then to the earth by the converted attitude.
        let q = UnitQuaternion::from_euler_angles(0.4, -0.7, 2.1);
        let q_ned = attitude_ned_frd_from_enu_flu(&q);
        for v in samples() {
            let via_quadsim = ned_from_enu(&(q * v));
            let via_firmware = q_ned * frd_from_flu(&v);
            assert!((via_quadsim - via_firmware).norm() < 1e-9 * (1.0 + v.norm()));
        }
    }

    #[test]
    fn level_and_facing_east_is_the_firmwares_yaw_of_ninety_degrees() {
        // quadsim's identity attitude faces east (x) and is level: in NED that is roll 0,
        // pitch 0, yaw +90° (east of north, clockwise seen from above).
        let q_ned = attitude_ned_frd_from_enu_flu(&UnitQuaternion::identity());
        let (roll, pitch, yaw) = q_ned.euler_angles();
        assert!(roll.abs() < 1e-12 && pitch.abs() < 1e-12, "{roll} {pitch}");
        assert!((yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12, "{yaw}");
        // Facing north in quadsim (yaw +90° counter-clockwise from east) is the firmware's yaw 0.
        let north = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let (_, _, yaw) = attitude_ned_frd_from_enu_flu(&north).euler_angles();
        assert!(yaw.abs() < 1e-12, "{yaw}");
        // A positive roll about forward turns FLU's left axis up, so the right side goes down:
        // the firmware's positive roll too. A positive pitch about FLU's left axis puts the nose
        // down: the firmware's negative pitch.
        let rolled = UnitQuaternion::from_euler_angles(0.3, 0.0, std::f64::consts::FRAC_PI_2);
        let (roll, _, _) = attitude_ned_frd_from_enu_flu(&rolled).euler_angles();
        assert!((roll - 0.3).abs() < 1e-12, "{roll}");
        let pitched = UnitQuaternion::from_euler_angles(0.0, 0.3, std::f64::consts::FRAC_PI_2);
        let (_, pitch, _) = attitude_ned_frd_from_enu_flu(&pitched).euler_angles();
        assert!((pitch + 0.3).abs() < 1e-12, "{pitch}");
    }
}
