//! [`JsonLink`]: quadsim's end of ArduPilot's JSON backend, a UDP socket in lockstep with the
//! firmware.

use std::io;
use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};
use std::time::{Duration, Instant};

use crate::{FdmReply, FlightDynamics, FrameAction, Lockstep, ServoPacket};

/// The largest datagram read: a 32-channel servo packet is 72 bytes, so anything that fills this
/// buffer is foreign (and dropped).
const DATAGRAM_BYTES: usize = 256;

/// How long the firmware may stay silent before the run ends, unless set otherwise: more than
/// the 10 s after which ArduPilot sends its frame again.
pub const DEFAULT_SILENCE: Duration = Duration::from_secs(15);

/// A frame the firmware asks the physics to fly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Frame {
    /// The next frame: fly `packet`'s servo outputs over its time step, then
    /// [`JsonLink::reply`].
    New(ServoPacket),
    /// The firmware restarted (its frame count went back): the world starts again; the packet is
    /// kept, and the next [`JsonLink::next_frame`] gives it, as [`Frame::New`].
    Restart(ServoPacket),
}

/// Why no frame came.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// Nothing (or nothing valid) came for `waited`.
    #[error("the firmware sent no valid frame for {waited:?}")]
    Silent {
        /// How long the link waited, wall clock.
        waited: Duration,
    },
    /// The socket failed.
    #[error("the socket failed: {0}")]
    Io(#[from] io::Error),
}

/// What the link has seen.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// The frame bookkeeping: new, repeated, lost frames and restarts.
    pub lockstep: Lockstep,
    /// Datagrams that were not servo packets (wrong magic or length), dropped.
    pub dropped: u64,
    /// Replies sent (repeats answered included).
    pub replies: u64,
}

/// quadsim's end of ArduPilot's JSON backend (`libraries/SITL/SIM_JSON.cpp`): bound to a UDP
/// port (9002 by ArduPilot's convention), it waits for the firmware's servo packet, hands each new
/// frame to the physics, and sends the one reply line the physics gives back to where the frame
/// came from. A repeated frame is answered with the very same line (nothing is stepped); a frame
/// count that goes back is a restart; a datagram that is not a servo packet is counted and
/// dropped; silence longer than the link's timeout ends the wait with [`LinkError::Silent`].
///
/// Reading and replying allocate nothing once the reply line has grown to its size (the first
/// frames).
#[derive(Debug)]
pub struct JsonLink {
    socket: UdpSocket,
    peer: Option<SocketAddr>,
    reply: FdmReply,
    replied: bool,
    pending: Option<ServoPacket>,
    silence: Duration,
    datagram: [u8; DATAGRAM_BYTES],
    stats: LinkStats,
}

impl JsonLink {
    /// Binds the link to `address` (`"127.0.0.1:9002"` for ArduPilot's default; port 0 for any
    /// free port, see [`Self::local_addr`]).
    ///
    /// # Errors
    /// When the socket cannot be bound.
    pub fn bind(address: impl ToSocketAddrs) -> io::Result<Self> {
        let socket = UdpSocket::bind(address)?;
        socket.set_read_timeout(Some(DEFAULT_SILENCE))?;
        Ok(Self {
            socket,
            peer: None,
            reply: FdmReply::new(),
            replied: false,
            pending: None,
            silence: DEFAULT_SILENCE,
            datagram: [0; DATAGRAM_BYTES],
            stats: LinkStats::default(),
        })
    }

    /// The address the link listens on.
    ///
    /// # Errors
    /// When the socket cannot tell.
    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// How long the firmware may stay silent before [`Self::next_frame`] gives up (at least 1 ms).
    ///
    /// # Errors
    /// When the socket refuses the timeout.
    pub fn set_silence_timeout(&mut self, silence: Duration) -> io::Result<()> {
        let silence = silence.max(Duration::from_millis(1));
        self.socket.set_read_timeout(Some(silence))?;
        self.silence = silence;
        Ok(())
    }

    /// The silence after which the link gives up.
    pub fn silence_timeout(&self) -> Duration {
        self.silence
    }

    /// What the link has seen so far.
    pub fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// The address of the firmware (the source of the latest frame).
    pub fn peer(&self) -> Option<SocketAddr> {
        self.peer
    }

    /// Waits for the next frame to fly, answering repeated frames with the last reply on the
    /// way.
    ///
    /// # Errors
    /// [`LinkError::Silent`] when no valid frame came within the silence timeout;
    /// [`LinkError::Io`] when the socket failed.
    pub fn next_frame(&mut self) -> Result<Frame, LinkError> {
        if let Some(packet) = self.pending.take() {
            // The world has started again: no reply is owed for a repeat of this frame yet.
            self.replied = false;
            return Ok(Frame::New(packet));
        }
        let started = Instant::now();
        loop {
            let (len, from) = match self.socket.recv_from(&mut self.datagram) {
                Ok(received) => received,
                Err(e) if is_timeout(&e) => {
                    return Err(LinkError::Silent {
                        waited: started.elapsed(),
                    });
                }
                // A reply sent to a firmware that has just gone away comes back as "connection
                // refused" on some systems: the firmware may come back, so wait on.
                Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => {
                    self.check_patience(started)?;
                    continue;
                }
                Err(e) => return Err(e.into()),
            };
            let packet = match ServoPacket::decode(&self.datagram[..len]) {
                Ok(packet) => packet,
                Err(_) => {
                    self.stats.dropped += 1;
                    self.check_patience(started)?;
                    continue;
                }
            };
            self.peer = Some(from);
            match self.stats.lockstep.on_frame(&packet) {
                FrameAction::Step { .. } => return Ok(Frame::New(packet)),
                FrameAction::Reset { .. } => {
                    self.pending = Some(packet);
                    return Ok(Frame::Restart(packet));
                }
                FrameAction::Repeat => {
                    if self.replied {
                        self.send_line()?;
                    }
                    self.check_patience(started)?;
                }
            }
        }
    }

    /// Sends the reply to the frame last given by [`Self::next_frame`]: `fdm` as one JSON line.
    ///
    /// # Errors
    /// When the socket failed.
    pub fn reply(&mut self, fdm: &FlightDynamics) -> io::Result<()> {
        self.reply.write(fdm);
        self.replied = true;
        self.send_line()
    }

    /// The reply line last sent.
    pub fn last_reply(&self) -> &str {
        self.reply.line()
    }

    fn send_line(&mut self) -> io::Result<()> {
        if let Some(peer) = self.peer {
            match self.socket.send_to(self.reply.line().as_bytes(), peer) {
                Ok(_) => self.stats.replies += 1,
                // The firmware has gone (its port closed): silence will tell.
                Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => {}
                Err(e) => return Err(e),
            }
        }
        Ok(())
    }

    /// A stream of invalid datagrams or repeats is silence too once it has lasted the timeout.
    fn check_patience(&self, started: Instant) -> Result<(), LinkError> {
        let waited = started.elapsed();
        if waited >= self.silence {
            Err(LinkError::Silent { waited })
        } else {
            Ok(())
        }
    }
}

fn is_timeout(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
    )
}
