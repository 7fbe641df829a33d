//! [`Lockstep`]: what each of the firmware's frames asks of the physics.

use crate::ServoPacket;

/// What to do with a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrameAction {
    /// A new frame: step the physics over `dt_s` under its servo outputs, then reply.
    Step {
        /// The frame's time step, s.
        dt_s: f64,
    },
    /// The frame the physics already answered (a resend): send the same reply again, step
    /// nothing.
    Repeat,
    /// The frame count went back (the firmware restarted): reset the world to its start, then
    /// step this frame.
    Reset {
        /// The frame's time step, s.
        dt_s: f64,
    },
}

/// The frame bookkeeping of a lockstep run: the firmware waits for each reply, so every frame is
/// answered exactly once (repeats with the same reply) and a run is as repeatable as the two
/// programs are.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Lockstep {
    last_frame: Option<u32>,
    /// New frames stepped.
    pub frames: u64,
    /// Frames that came again.
    pub repeats: u64,
    /// Frames the count skipped (lost on the way).
    pub lost: u64,
    /// Restarts of the firmware seen.
    pub resets: u64,
}

impl Lockstep {
    /// No frame yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The action for `packet`, counted.
    pub fn on_frame(&mut self, packet: &ServoPacket) -> FrameAction {
        let count = packet.frame_count;
        let dt_s = packet.dt_s();
        let action = match self.last_frame {
            None => FrameAction::Step { dt_s },
            Some(last) if count == last => FrameAction::Repeat,
            Some(last) if count < last => FrameAction::Reset { dt_s },
            Some(last) => {
                self.lost += u64::from(count - last - 1);
                FrameAction::Step { dt_s }
            }
        };
        match action {
            FrameAction::Repeat => self.repeats += 1,
            FrameAction::Reset { .. } => {
                self.resets += 1;
                self.frames += 1;
            }
            FrameAction::Step { .. } => self.frames += 1,
        }
        self.last_frame = Some(count);
        action
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(count: u32) -> ServoPacket {
        ServoPacket {
            frame_rate_hz: 400,
            frame_count: count,
            pwm_us: [1500; 32],
            channels: 16,
        }
    }

    #[test]
    fn new_repeated_lost_and_reset_frames() {
        let mut l = Lockstep::new();
        let step = FrameAction::Step { dt_s: 0.0025 };
        assert_eq!(l.on_frame(&frame(7)), step);
        assert_eq!(l.on_frame(&frame(8)), step);
        assert_eq!(l.on_frame(&frame(8)), FrameAction::Repeat);
        assert_eq!(l.on_frame(&frame(11)), step);
        assert_eq!(l.on_frame(&frame(2)), FrameAction::Reset { dt_s: 0.0025 });
        assert_eq!(l.on_frame(&frame(3)), step);
        assert_eq!((l.frames, l.repeats, l.lost, l.resets), (5, 1, 2, 1));
    }
}
