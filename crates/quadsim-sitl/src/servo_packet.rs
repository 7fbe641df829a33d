//! [`ServoPacket`]: what ArduPilot's JSON SITL backend sends each frame.

/// Magic of the packet with 16 PWM channels.
pub const MAGIC_16: u16 = 18458;
/// Magic of the packet with 32 PWM channels (ArduPilot's `SERVO_32_ENABLE = 1`).
pub const MAGIC_32: u16 = 29569;
/// Bytes before the PWM values: magic, frame rate (u16), frame count (u32).
const HEADER_BYTES: usize = 8;

/// Why a datagram is not a servo packet. The bridge counts and drops such datagrams.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PacketError {
    /// Too short to hold even the magic.
    #[error("a {len}-byte datagram is too short for a servo packet (at least 2 bytes of magic)")]
    TooShort {
        /// The datagram's length, bytes.
        len: usize,
    },
    /// A magic of neither packet.
    #[error("magic {magic} is neither {MAGIC_16} (16 channels) nor {MAGIC_32} (32 channels)")]
    UnknownMagic {
        /// The magic read.
        magic: u16,
    },
    /// The magic's packet has another length.
    #[error("a servo packet with magic {magic} is {expected} bytes, this one is {len}")]
    WrongLength {
        /// The magic read.
        magic: u16,
        /// The datagram's length, bytes.
        len: usize,
        /// The length that magic's packet has, bytes.
        expected: usize,
    },
    /// A frame rate of zero: no time step.
    #[error("frame rate 0 Hz: the firmware's frame rate (SIM_RATE_HZ) must be at least 1 Hz")]
    ZeroFrameRate,
}

/// One frame of ArduPilot's JSON backend, little-endian on the wire:
/// `u16 magic, u16 frame_rate, u32 frame_count, u16 pwm[16 or 32]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ServoPacket {
    /// The time step the firmware asks for, as a rate, Hz (`SIM_RATE_HZ`).
    pub frame_rate_hz: u16,
    /// The frame's number: one more than the last for a new frame, the same for a repeat, back
    /// to a small number when the firmware restarted.
    pub frame_count: u32,
    /// Servo outputs, µs (typically 1000–2000); the channels past `channels` are 0.
    pub pwm_us: [u16; 32],
    /// 16 or 32.
    pub channels: usize,
}

impl ServoPacket {
    /// Decodes one datagram, its magic and length checked.
    ///
    /// # Errors
    /// [`PacketError`] for anything that is not a servo packet.
    pub fn decode(datagram: &[u8]) -> Result<Self, PacketError> {
        let len = datagram.len();
        if len < 2 {
            return Err(PacketError::TooShort { len });
        }
        let magic = u16::from_le_bytes([datagram[0], datagram[1]]);
        let channels = match magic {
            MAGIC_16 => 16,
            MAGIC_32 => 32,
            _ => return Err(PacketError::UnknownMagic { magic }),
        };
        let expected = HEADER_BYTES + 2 * channels;
        if len != expected {
            return Err(PacketError::WrongLength {
                magic,
                len,
                expected,
            });
        }
        let frame_rate_hz = u16::from_le_bytes([datagram[2], datagram[3]]);
        if frame_rate_hz == 0 {
            return Err(PacketError::ZeroFrameRate);
        }
        let frame_count = u32::from_le_bytes([datagram[4], datagram[5], datagram[6], datagram[7]]);
        let mut pwm_us = [0u16; 32];
        for (k, pwm) in pwm_us.iter_mut().take(channels).enumerate() {
            let at = HEADER_BYTES + 2 * k;
            *pwm = u16::from_le_bytes([datagram[at], datagram[at + 1]]);
        }
        Ok(Self {
            frame_rate_hz,
            frame_count,
            pwm_us,
            channels,
        })
    }

    /// The packet's bytes, as the firmware sends them (for tests that play the firmware's side).
    pub fn encode(&self, out: &mut Vec<u8>) {
        out.clear();
        let magic = if self.channels == 32 {
            MAGIC_32
        } else {
            MAGIC_16
        };
        out.extend_from_slice(&magic.to_le_bytes());
        out.extend_from_slice(&self.frame_rate_hz.to_le_bytes());
        out.extend_from_slice(&self.frame_count.to_le_bytes());
        for pwm in &self.pwm_us[..self.channels.min(32)] {
            out.extend_from_slice(&pwm.to_le_bytes());
        }
    }

    /// The time step the frame asks for, s.
    pub fn dt_s(&self) -> f64 {
        1.0 / f64::from(self.frame_rate_hz)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn packet(channels: usize) -> ServoPacket {
        let mut pwm_us = [0u16; 32];
        for (k, p) in pwm_us.iter_mut().take(channels).enumerate() {
            *p = 1000 + 37 * k as u16;
        }
        ServoPacket {
            frame_rate_hz: 1200,
            frame_count: 0x0102_0304,
            pwm_us,
            channels,
        }
    }

    #[test]
    fn both_packets_round_trip_with_their_byte_layout() {
        let mut bytes = Vec::new();
        for channels in [16, 32] {
            let p = packet(channels);
            p.encode(&mut bytes);
            assert_eq!(bytes.len(), 8 + 2 * channels);
            assert_eq!(ServoPacket::decode(&bytes), Ok(p));
        }
        // The 16-channel layout, byte by byte: magic 18458 = 0x481A, rate 1200 = 0x04B0.
        packet(16).encode(&mut bytes);
        assert_eq!(
            &bytes[..10],
            &[0x1A, 0x48, 0xB0, 0x04, 0x04, 0x03, 0x02, 0x01, 0xE8, 0x03]
        );
        assert!((packet(16).dt_s() - 1.0 / 1200.0).abs() < 1e-18);
    }

    #[test]
    fn malformed_and_foreign_datagrams_are_errors() {
        let mut bytes = Vec::new();
        packet(16).encode(&mut bytes);
        assert_eq!(
            ServoPacket::decode(&[]),
            Err(PacketError::TooShort { len: 0 })
        );
        assert_eq!(
            ServoPacket::decode(&bytes[..39]),
            Err(PacketError::WrongLength {
                magic: MAGIC_16,
                len: 39,
                expected: 40
            })
        );
        let mut long = bytes.clone();
        long.push(0);
        assert!(matches!(
            ServoPacket::decode(&long),
            Err(PacketError::WrongLength { len: 41, .. })
        ));
        let mut foreign = bytes.clone();
        foreign[0] = 0xFF;
        assert!(matches!(
            ServoPacket::decode(&foreign),
            Err(PacketError::UnknownMagic { .. })
        ));
        let mut no_rate = bytes.clone();
        no_rate[2] = 0;
        no_rate[3] = 0;
        assert_eq!(
            ServoPacket::decode(&no_rate),
            Err(PacketError::ZeroFrameRate)
        );
        // A 16-channel magic on a 32-channel length, and the other way round.
        let mut p32 = Vec::new();
        packet(32).encode(&mut p32);
        p32[..2].copy_from_slice(&MAGIC_16.to_le_bytes());
        assert!(matches!(
            ServoPacket::decode(&p32),
            Err(PacketError::WrongLength {
                expected: 40,
                len: 72,
                ..
            })
        ));
    }

    #[test]
    fn any_bytes_decode_or_fail_without_panicking() {
        // A deterministic sweep of lengths and contents (a fuzz target in miniature).
        let mut x: u32 = 1;
        for len in 0..80 {
            for _ in 0..50 {
                let bytes: Vec<u8> = (0..len)
                    .map(|_| {
                        x ^= x << 13;
                        x ^= x >> 17;
                        x ^= x << 5;
                        x as u8
                    })
                    .collect();
                let _ = ServoPacket::decode(&bytes);
            }
        }
    }
}
