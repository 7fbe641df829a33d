//! Betaflight's simulator packets (`src/platform/SIMULATOR/target/SITL/target.h` of the
//! firmware), little-endian on the wire, packed as the firmware's C structs are.

/// The flight dynamics packet quadsim sends to the firmware (UDP 9003), in the firmware's frames
/// (see [`crate::betaflight::frames`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FdmPacket {
    /// Simulated time, s: the firmware's clock runs at the rate these advance.
    pub timestamp_s: f64,
    /// Gyro, rad/s, in the order and signs the firmware expects.
    pub gyro: [f64; 3],
    /// Accelerometer, m/s², likewise.
    pub accel: [f64; 3],
    /// Attitude quaternion `[w, x, y, z]`.
    pub attitude_wxyz: [f64; 4],
    /// Velocity, m/s (east, north, up: the firmware's virtual GPS).
    pub velocity: [f64; 3],
    /// Position (longitude °, latitude °, altitude m: the firmware's virtual GPS).
    pub position: [f64; 3],
    /// Static pressure, Pa.
    pub pressure_pa: f64,
}

impl FdmPacket {
    /// Bytes on the wire: 18 doubles.
    pub const BYTES: usize = 18 * 8;

    /// The packet's bytes.
    pub fn encode(&self, out: &mut [u8; Self::BYTES]) {
        let (timestamp, pressure) = ([self.timestamp_s], [self.pressure_pa]);
        let values = timestamp
            .iter()
            .chain(&self.gyro)
            .chain(&self.accel)
            .chain(&self.attitude_wxyz)
            .chain(&self.velocity)
            .chain(&self.position)
            .chain(&pressure);
        for (k, v) in values.enumerate() {
            out[8 * k..8 * k + 8].copy_from_slice(&v.to_le_bytes());
        }
    }
}

/// RC channels quadsim sends to the firmware (UDP 9004): pulses in µs, 1000–2000, in the
/// firmware's channel map (AETR by default: roll, pitch, throttle, yaw, then AUX1…).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RcPacket {
    /// Simulated time, s.
    pub timestamp_s: f64,
    /// The 16 channels, µs.
    pub channels_us: [u16; 16],
}

impl RcPacket {
    /// Bytes on the wire: a double and 16 `u16`.
    pub const BYTES: usize = 8 + 16 * 2;

    /// The packet's bytes.
    pub fn encode(&self, out: &mut [u8; Self::BYTES]) {
        out[..8].copy_from_slice(&self.timestamp_s.to_le_bytes());
        for (k, c) in self.channels_us.iter().enumerate() {
            out[8 + 2 * k..10 + 2 * k].copy_from_slice(&c.to_le_bytes());
        }
    }
}

/// The firmware's motor packet (to UDP 9002): four motor outputs in [0, 1] (3D mode: [−1, 1]),
/// already in the order of ArduPilot's quad X (front right, rear left, front left, rear right:
/// the firmware's SITL remaps its own motor order to it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorPacket {
    /// The outputs.
    pub motors: [f32; 4],
}

impl MotorPacket {
    /// Bytes on the wire: four floats.
    pub const BYTES: usize = 16;

    /// Decodes a datagram of exactly [`Self::BYTES`] bytes with finite outputs; `None` for
    /// anything else (counted and dropped by the link).
    pub fn decode(datagram: &[u8]) -> Option<Self> {
        if datagram.len() != Self::BYTES {
            return None;
        }
        let mut motors = [0f32; 4];
        for (k, m) in motors.iter_mut().enumerate() {
            let b = &datagram[4 * k..4 * k + 4];
            *m = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        }
        motors
            .iter()
            .all(|m| m.is_finite())
            .then_some(Self { motors })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fdm_fields_sit_where_the_firmwares_struct_has_them() {
        let p = FdmPacket {
            timestamp_s: 1.5,
            gyro: [1.0, 2.0, 3.0],
            accel: [4.0, 5.0, 6.0],
            attitude_wxyz: [7.0, 8.0, 9.0, 10.0],
            velocity: [11.0, 12.0, 13.0],
            position: [14.0, 15.0, 16.0],
            pressure_pa: 101_325.0,
        };
        let mut bytes = [0u8; FdmPacket::BYTES];
        p.encode(&mut bytes);
        let at = |k: usize| f64::from_le_bytes(bytes[8 * k..8 * k + 8].try_into().unwrap());
        assert_eq!(at(0), 1.5);
        for k in 1..17 {
            assert_eq!(at(k), k as f64);
        }
        assert_eq!(at(17), 101_325.0);
    }

    #[test]
    fn rc_and_motor_packets() {
        let mut channels_us = [1000u16; 16];
        channels_us[2] = 1400;
        let mut bytes = [0u8; RcPacket::BYTES];
        RcPacket {
            timestamp_s: 2.0,
            channels_us,
        }
        .encode(&mut bytes);
        assert_eq!(f64::from_le_bytes(bytes[..8].try_into().unwrap()), 2.0);
        assert_eq!(u16::from_le_bytes([bytes[12], bytes[13]]), 1400);

        let mut datagram = Vec::new();
        for m in [0.1f32, 0.2, 0.3, 0.4] {
            datagram.extend_from_slice(&m.to_le_bytes());
        }
        assert_eq!(
            MotorPacket::decode(&datagram).unwrap().motors,
            [0.1, 0.2, 0.3, 0.4]
        );
        assert!(MotorPacket::decode(&datagram[..15]).is_none());
        datagram[..4].copy_from_slice(&f32::NAN.to_le_bytes());
        assert!(MotorPacket::decode(&datagram).is_none());
    }
}
