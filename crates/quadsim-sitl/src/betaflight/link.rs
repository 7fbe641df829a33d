//! [`BetaflightLink`]: quadsim's end of Betaflight's simulator protocol, three UDP ports on the
//! firmware's host.

use std::io;
use std::net::{IpAddr, Ipv4Addr, SocketAddr, UdpSocket};
use std::time::Duration;

use super::pacing::SendPacing;
use super::packets::{FdmPacket, MotorPacket, RcPacket};

/// The firmware's ports (fixed in its SITL target): it sends its motors to 9002 and reads the
/// flight dynamics on 9003 and RC on 9004.
pub const MOTOR_PORT: u16 = 9002;
/// See [`MOTOR_PORT`].
pub const STATE_PORT: u16 = 9003;
/// See [`MOTOR_PORT`].
pub const RC_PORT: u16 = 9004;

/// What the link has seen.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BetaflightStats {
    /// Flight dynamics packets sent.
    pub sent: u64,
    /// Of them, answered by a motor packet within the wait.
    pub answered: u64,
    /// Datagrams on the motor port that were not motor packets, dropped.
    pub dropped: u64,
    /// Packets sent again, unanswered after three usual intervals.
    pub resent: u64,
    /// Wall-clock time spent holding a new packet back so that it does not follow the previous
    /// datagram too closely (see [`BetaflightLink::exchange`]), s.
    pub held_back_s: f64,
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
    stale_answer_possible: bool,
    wait: Duration,
    pacing: SendPacing,
    stats: BetaflightStats,
}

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
    /// port 0 for the motor port takes any free one, see [`Self::motor_address`]). A `wait`
    /// under 1 ms is taken as 1 ms (a socket's read timeout cannot be zero).
    ///
    /// # Errors
    /// When a port cannot be bound.
    pub fn bind_ports(host: IpAddr, ports: [u16; 3], wait: Duration) -> io::Result<Self> {
        let wait = wait.max(Duration::from_millis(1));
        let [motor_port, state_port, rc_port] = ports;
        let motors = UdpSocket::bind(SocketAddr::new(host, motor_port))?;
        let out = UdpSocket::bind(SocketAddr::new(host, 0))?;
        Ok(Self {
            motors,
            out,
            state_to: SocketAddr::new(host, state_port),
            rc_to: SocketAddr::new(host, rc_port),
            fdm_bytes: [0; FdmPacket::BYTES],
            rc_bytes: [0; RcPacket::BYTES],
            datagram: [0; 64],
            stale_answer_possible: false,
            wait,
            pacing: SendPacing::default(),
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
    /// within the wait (the firmware is starting, busy or gone). Unanswered after three usual
    /// intervals between packets (2 ms at least), the same packet is sent again, and so on within
    /// the wait: the firmware takes a packet of the same timestamp as no time passed, so its
    /// clock is not slowed down by the wait. A new packet never follows the previous datagram by
    /// less than half the usual interval: the firmware rates its clock by that gap, and a gap of
    /// microseconds (a late answer arriving just after a packet went again) made its clock leap,
    /// and the firmware disarmed the vehicle in the air (the `pacing` module says more).
    ///
    /// # Errors
    /// When a socket fails.
    pub fn exchange(&mut self, fdm: &FdmPacket) -> io::Result<Option<MotorPacket>> {
        if self.stale_answer_possible {
            // An answer that came after its wait, or a second answer to a packet sent twice, is
            // stale now: drop it.
            self.motors.set_nonblocking(true)?;
            while self.motors.recv(&mut self.datagram).is_ok() {}
            self.motors.set_nonblocking(false)?;
        }
        self.stats.held_back_s += self.pacing.wait_for_new().as_secs_f64();
        fdm.encode(&mut self.fdm_bytes);
        ignore_refused(self.out.send_to(&self.fdm_bytes, self.state_to))?;
        self.pacing.sent_new();
        self.stats.sent += 1;
        let resend_after = self.pacing.resend_after();
        self.motors
            .set_read_timeout(Some(resend_after.min(self.wait)))?;
        let mut waited = Duration::ZERO;
        self.stale_answer_possible = false;
        loop {
            match self.motors.recv(&mut self.datagram) {
                Ok(n) => match MotorPacket::decode(&self.datagram[..n]) {
                    Some(packet) => {
                        self.stats.answered += 1;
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
                    waited += resend_after;
                    self.stale_answer_possible = true;
                    if waited >= self.wait {
                        return Ok(None);
                    }
                    ignore_refused(self.out.send_to(&self.fdm_bytes, self.state_to))?;
                    self.pacing.sent_again();
                    self.stats.resent += 1;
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
