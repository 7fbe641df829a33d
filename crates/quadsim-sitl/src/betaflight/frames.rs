//! What Betaflight's SITL expects in its flight dynamics packet, from quadsim's REP 103 frames
//! (world ENU, body FLU), each a named function with its inverse.
//!
//! The firmware's own conventions, as its `sitl.c` reads the packet: it takes the gyro as FRD
//! body rates and negates their y and z (so its body frame is forward-left-up); it negates all
//! three accelerometer components (so it reads `+g` on z at rest when sent `−g`); it takes the
//! attitude quaternion as its own body-to-earth attitude, in a z-up earth; with its virtual GPS
//! (on in the SITL target) the position is longitude, latitude and altitude and the velocity
//! east-north-up.

use nalgebra::{UnitQuaternion, Vector3};

use crate::frames;

/// The home the virtual GPS reports the ENU origin at (PX4 SITL's default home, Zürich).
pub const HOME_LATITUDE_DEG: f64 = 47.397742;
/// The home's longitude, °.
pub const HOME_LONGITUDE_DEG: f64 = 8.545594;
/// The home's altitude above sea level, m.
pub const HOME_ALTITUDE_M: f64 = 488.0;
/// The mean Earth radius of the flat-Earth approximation, m.
const EARTH_RADIUS_M: f64 = 6_371_000.0;

/// The packet's gyro of quadsim's body rates (FLU, rad/s): FRD rates.
pub fn gyro_from_rates_body(rates_flu: &Vector3<f64>) -> [f64; 3] {
    frames::frd_from_flu(rates_flu).into()
}

/// quadsim's body rates (FLU) of a packet's gyro.
pub fn rates_body_from_gyro(gyro: &[f64; 3]) -> Vector3<f64> {
    frames::flu_from_frd(&Vector3::from(*gyro))
}

/// The packet's accelerometer of quadsim's specific force (FLU, m/s², `+g` up at rest): its
/// negation, which the firmware negates back.
pub fn accel_from_specific_force_body(specific_force_flu: &Vector3<f64>) -> [f64; 3] {
    (-specific_force_flu).into()
}

/// quadsim's specific force (FLU) of a packet's accelerometer.
pub fn specific_force_body_from_accel(accel: &[f64; 3]) -> Vector3<f64> {
    -Vector3::from(*accel)
}

/// The packet's attitude `[w, x, y, z]` of quadsim's (FLU body to ENU world), `w ≥ 0`.
pub fn attitude_wxyz_from_attitude(attitude_enu_flu: &UnitQuaternion<f64>) -> [f64; 4] {
    let q = attitude_enu_flu.quaternion();
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.w, s * q.i, s * q.j, s * q.k]
}

/// quadsim's attitude of a packet's `[w, x, y, z]`.
pub fn attitude_from_attitude_wxyz(wxyz: &[f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        wxyz[0], wxyz[1], wxyz[2], wxyz[3],
    ))
}

/// The virtual GPS's position (longitude °, latitude °, altitude m) of an ENU position about
/// the home (flat Earth: exact to millimetres over the few hundred metres of a world).
pub fn gps_from_position_world(position_enu: &Vector3<f64>) -> [f64; 3] {
    let latitude_rad = HOME_LATITUDE_DEG.to_radians();
    [
        HOME_LONGITUDE_DEG + (position_enu.x / (EARTH_RADIUS_M * latitude_rad.cos())).to_degrees(),
        HOME_LATITUDE_DEG + (position_enu.y / EARTH_RADIUS_M).to_degrees(),
        HOME_ALTITUDE_M + position_enu.z,
    ]
}

/// The ENU position of a virtual GPS position.
pub fn position_world_from_gps(gps: &[f64; 3]) -> Vector3<f64> {
    let latitude_rad = HOME_LATITUDE_DEG.to_radians();
    Vector3::new(
        (gps[0] - HOME_LONGITUDE_DEG).to_radians() * EARTH_RADIUS_M * latitude_rad.cos(),
        (gps[1] - HOME_LATITUDE_DEG).to_radians() * EARTH_RADIUS_M,
        gps[2] - HOME_ALTITUDE_M,
    )
}

/// Static pressure of the ISA troposphere at `altitude_m` above sea level, Pa.
pub fn pressure_pa(altitude_m: f64) -> f64 {
    101_325.0 * (1.0 - 2.255_77e-5 * altitude_m).powf(5.255_88)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the firmware makes of the packet's gyro and accelerometer (its `sitl.c`, restated):
    /// `(g0, −g1, −g2)` and `(−a0, −a1, −a2)`.
    fn firmware_gyro(g: &[f64; 3]) -> Vector3<f64> {
        Vector3::new(g[0], -g[1], -g[2])
    }
    fn firmware_accel(a: &[f64; 3]) -> Vector3<f64> {
        Vector3::new(-a[0], -a[1], -a[2])
    }

    #[test]
    fn each_map_goes_both_ways() {
        let v = Vector3::new(0.3, -1.7, 9.2);
        assert_eq!(rates_body_from_gyro(&gyro_from_rates_body(&v)), v);
        assert_eq!(
            specific_force_body_from_accel(&accel_from_specific_force_body(&v)),
            v
        );
        let q = UnitQuaternion::from_euler_angles(0.2, -0.4, 2.5);
        let back = attitude_from_attitude_wxyz(&attitude_wxyz_from_attitude(&q));
        assert!(back.angle_to(&q) < 1e-12);
        let p = Vector3::new(123.4, -56.7, 8.9);
        assert!((position_world_from_gps(&gps_from_position_world(&p)) - p).norm() < 1e-6);
    }

    #[test]
    fn the_firmware_reads_quadsims_body_frame_and_g_up_at_rest() {
        let rates = Vector3::new(0.1, 0.2, 0.3);
        assert_eq!(firmware_gyro(&gyro_from_rates_body(&rates)), rates);
        let at_rest = Vector3::new(0.0, 0.0, 9.80665);
        assert_eq!(
            firmware_accel(&accel_from_specific_force_body(&at_rest)),
            at_rest
        );
    }

    #[test]
    fn a_right_side_down_roll_is_the_firmwares_positive_roll() {
        // The firmware's roll of its attitude: atan2 of the earth-z components of the body's y
        // and z axes.
        let q = attitude_from_attitude_wxyz(&attitude_wxyz_from_attitude(
            &UnitQuaternion::from_euler_angles(0.3, 0.0, 0.0),
        ));
        let y_body = q * Vector3::y();
        let z_body = q * Vector3::z();
        let roll = y_body.z.atan2(z_body.z);
        assert!((roll - 0.3).abs() < 1e-12, "{roll}");
        // quadsim's +0.3 rad about forward is right side down.
        let right_wing = q * -Vector3::y();
        assert!(right_wing.z < 0.0);
    }

    #[test]
    fn pressure_and_home() {
        assert!((pressure_pa(0.0) - 101_325.0).abs() < 1e-9);
        // ISA: 89 875 Pa at 1000 m.
        assert!((pressure_pa(1000.0) - 89_875.0).abs() < 5.0);
        let home = gps_from_position_world(&Vector3::zeros());
        assert_eq!(
            home,
            [HOME_LONGITUDE_DEG, HOME_LATITUDE_DEG, HOME_ALTITUDE_M]
        );
        // 111.2 km per degree of latitude.
        let north = gps_from_position_world(&Vector3::new(0.0, 1000.0, 0.0));
        assert!(((north[1] - HOME_LATITUDE_DEG) * 111_195.0 - 1000.0).abs() < 0.5);
    }
}
