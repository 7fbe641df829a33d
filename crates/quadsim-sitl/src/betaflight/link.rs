//! [`BetaflightLink`]: quadsim's end of Betaflight's simulator protocol, three UDP ports on the
//! firmware's host.

use std::io;
use std::net::{IpAddr, Ipv4Addr, SocketAddr, UdpSocket};
use std::time::Duration;

use super::packets::{FdmPacket, MotorPacket, RcPacket};

/// The firmware's ports (fixed in its SITL target): it sends its motors to 9002 and reads the
/// flight dynamics on 9003 and RC on 9004.
pub const MOTOR_PORT: u16 = 9002;
/// See [`MOTOR_PORT`].
pub const STATE_PORT: u16 = 9003;
/// See [`MOTOR_PORT`].
pub const RC_PORT: u16 = 9004;

/// What the link has seen.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BetaflightStats {
    /// Flight dynamics packets sent.
    pub sent: u64,
    /// Of them, answered by a motor packet within the wait.
    pub answered: u64,
    /// Datagrams on the motor port that were not motor packets, dropped.
    pub dropped: u64,
}

/// The sockets: the motor port bound on the firmware's host, one socket sending the flight
/// dynamics and the RC. Betaflight is not lockstep — it runs on its own clock, scaled to the
/// timestamps it receives — but it sends one motor packet per flight dynamics packet, after its
/// next motor update: [`Self::exchange`] sends one and waits (up to its wait) for the answer.
#[derive(Debug)]
pub struct BetaflightLink {
    motors: UdpSocket,
    out: UdpSocket,
    state_to: SocketAddr,
    rc_to: SocketAddr,
    fdm_bytes: [u8; FdmPacket::BYTES],
    rc_bytes: [u8; RcPacket::BYTES],
    datagram: [u8; 64],
    missed_last: bool,
    resends: u32,
    stats: BetaflightStats,
}

/// How long to wait for an answer before sending the same packet again.
const RESEND_AFTER: Duration = Duration::from_millis(2);

impl BetaflightLink {
    /// Binds the motor port on loopback (the firmware's default host), waiting up to `wait` for
    /// each motor packet.
    ///
    /// # Errors
    /// When a port cannot be bound (another simulator holds UDP 9002).
    pub fn bind_loopback(wait: Duration) -> io::Result<Self> {
        Self::bind(IpAddr::V4(Ipv4Addr::LOCALHOST), wait)
    }

    /// Binds the motor port on `host`, the firmware's host.
    ///
    /// # Errors
    /// When a port cannot be bound.
    pub fn bind(host: IpAddr, wait: Duration) -> io::Result<Self> {
        Self::bind_ports(host, [MOTOR_PORT, STATE_PORT, RC_PORT], wait)
    }

    /// Binds the motor port `ports[0]` on `host` and sends the flight dynamics to `ports[1]` and
    /// the RC to `ports[2]` (a firmware built with other ports, or a test playing the firmware;
    /// port 0 for the motor port takes any free one, see [`Self::motor_address`]).
    ///
    /// # Errors
    /// When a port cannot be bound.
    pub fn bind_ports(host: IpAddr, ports: [u16; 3], wait: Duration) -> io::Result<Self> {
        let [motor_port, state_port, rc_port] = ports;
        let motors = UdpSocket::bind(SocketAddr::new(host, motor_port))?;
        motors.set_read_timeout(Some(RESEND_AFTER))?;
        let resends = (wait.as_secs_f64() / RESEND_AFTER.as_secs_f64())
            .ceil()
            .max(1.0) as u32;
        let out = UdpSocket::bind(SocketAddr::new(host, 0))?;
        Ok(Self {
            motors,
            out,
            state_to: SocketAddr::new(host, state_port),
            rc_to: SocketAddr::new(host, rc_port),
            fdm_bytes: [0; FdmPacket::BYTES],
            rc_bytes: [0; RcPacket::BYTES],
            datagram: [0; 64],
            missed_last: false,
            resends,
            stats: BetaflightStats::default(),
        })
    }

    /// Where the link takes the firmware's motor packets.
    ///
    /// # Errors
    /// When the socket cannot tell.
    pub fn motor_address(&self) -> io::Result<SocketAddr> {
        self.motors.local_addr()
    }

    /// What the link has seen.
    pub fn stats(&self) -> &BetaflightStats {
        &self.stats
    }

    /// Sends the RC channels.
    ///
    /// # Errors
    /// When the socket fails.
    pub fn send_rc(&mut self, rc: &RcPacket) -> io::Result<()> {
        rc.encode(&mut self.rc_bytes);
        ignore_refused(self.out.send_to(&self.rc_bytes, self.rc_to))
    }

    /// Sends `fdm` and waits for the motor packet it is answered with: `None` when none came
    /// within the wait (the firmware is starting, busy or gone). Unanswered, the same packet is
    /// sent again every 2 ms within the wait: the firmware takes a packet of the same timestamp
    /// as no time passed, so its clock is not slowed down by the wait.
    ///
    /// # Errors
    /// When a socket fails.
    pub fn exchange(&mut self, fdm: &FdmPacket) -> io::Result<Option<MotorPacket>> {
        if self.missed_last {
            // An answer that came after its wait is stale now: drop it.
            self.motors.set_nonblocking(true)?;
            while self.motors.recv(&mut self.datagram).is_ok() {}
            self.motors.set_nonblocking(false)?;
        }
        fdm.encode(&mut self.fdm_bytes);
        ignore_refused(self.out.send_to(&self.fdm_bytes, self.state_to))?;
        self.stats.sent += 1;
        let mut resent = 0;
        loop {
            match self.motors.recv(&mut self.datagram) {
                Ok(n) => match MotorPacket::decode(&self.datagram[..n]) {
                    Some(packet) => {
                        self.stats.answered += 1;
                        self.missed_last = false;
                        return Ok(Some(packet));
                    }
                    None => self.stats.dropped += 1,
                },
                Err(e)
                    if matches!(
                        e.kind(),
                        io::ErrorKind::WouldBlock
                            | io::ErrorKind::TimedOut
                            | io::ErrorKind::ConnectionRefused
                    ) =>
                {
                    if resent + 1 >= self.resends {
                        self.missed_last = true;
                        return Ok(None);
                    }
                    resent += 1;
                    ignore_refused(self.out.send_to(&self.fdm_bytes, self.state_to))?;
                }
                Err(e) => return Err(e),
            }
        }
    }
}

/// A datagram to a port nobody listens on yet (the firmware starting) is not an error.
fn ignore_refused(sent: io::Result<usize>) -> io::Result<()> {
    match sent {
        Ok(_) => Ok(()),
        Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => Ok(()),
        Err(e) => Err(e),
    }
}
