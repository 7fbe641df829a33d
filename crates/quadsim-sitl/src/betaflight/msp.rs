//! [`flight_loop_period_us`]: whether the firmware's flight loop runs, asked over MSP.
//!
//! Betaflight's SITL opens its UART1 port (TCP 5761) in the middle of its initialisation, and
//! its scheduler can start without ever running the gyro and PID tasks: if more than two gyro
//! periods (250 µs at 8 kHz) of the firmware's clock pass between `schedulerInit` and the first
//! pass of the scheduler (a slow or preempted start), the scheduler's recovery from that overrun
//! leaves the gyro task's next start at least a microsecond away on every pass, and the SITL's
//! start margin is one microsecond: the flight loop never runs, and no motor output ever comes
//! (the start-up stall of docs/firmware-in-the-loop.md). The serial task still answers MSP, and
//! `MSP_STATUS` reports the PID task's latest period, zero until it has run.

use std::io::{self, Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// MSP v1 `MSP_STATUS`.
const MSP_STATUS: u8 = 101;
/// The request: `$M<`, no payload, the command, the checksum (size XOR command).
const STATUS_REQUEST: [u8; 6] = [b'$', b'M', b'<', 0, MSP_STATUS, MSP_STATUS];
/// The start of every MSP v1 answer.
const ANSWER_HEADER: &[u8] = b"$M>";
/// How long one request is waited for before it is sent again.
const ASK_EVERY: Duration = Duration::from_millis(100);

/// The PID task's period (µs) from the first `MSP_STATUS` answer on `port` (a connection to the
/// firmware's MSP port) that reports one, asking again every 100 ms; `None` if no answer within
/// `within` reported a period other than zero (the firmware not started, or its flight loop
/// never running).
///
/// # Errors
/// When the connection fails or is closed.
pub(crate) fn flight_loop_period_us(
    port: &mut TcpStream,
    within: Duration,
) -> io::Result<Option<u16>> {
    let deadline = Instant::now() + within;
    let mut received: Vec<u8> = Vec::with_capacity(256);
    let mut buffer = [0u8; 256];
    port.set_read_timeout(Some(ASK_EVERY))?;
    while Instant::now() < deadline {
        port.write_all(&STATUS_REQUEST)?;
        let asked = Instant::now();
        while asked.elapsed() < ASK_EVERY {
            match port.read(&mut buffer) {
                Ok(0) => {
                    return Err(io::Error::new(
                        io::ErrorKind::UnexpectedEof,
                        "the firmware closed its MSP port",
                    ));
                }
                Ok(n) => {
                    received.extend_from_slice(&buffer[..n]);
                    if let Some(period_us) = take_status_period(&mut received)
                        && period_us > 0
                    {
                        return Ok(Some(period_us));
                    }
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                    ) =>
                {
                    break;
                }
                Err(e) => return Err(e),
            }
        }
    }
    Ok(None)
}

/// Takes the complete `MSP_STATUS` answers out of `received` (and whatever came before them):
/// the last one's period, if any. An incomplete answer stays for the next read.
fn take_status_period(received: &mut Vec<u8>) -> Option<u16> {
    let mut period = None;
    loop {
        let Some(start) = received
            .windows(ANSWER_HEADER.len())
            .position(|w| w == ANSWER_HEADER)
        else {
            // Keep a possible start of a header.
            let keep = received.len().min(ANSWER_HEADER.len() - 1);
            received.drain(..received.len() - keep);
            return period;
        };
        let frame = &received[start..];
        // `$M>`, size, command, payload, checksum.
        if frame.len() < 5 || frame.len() < 6 + frame[3] as usize {
            received.drain(..start);
            return period;
        }
        let (size, command) = (frame[3] as usize, frame[4]);
        if command == MSP_STATUS && size >= 2 {
            period = Some(u16::from_le_bytes([frame[5], frame[6]]));
        }
        received.drain(..start + 6 + size);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::net::TcpListener;

    /// An `MSP_STATUS` answer reporting `period_us` (with the rest of a status payload).
    fn status_answer(period_us: u16) -> Vec<u8> {
        let mut payload = period_us.to_le_bytes().to_vec();
        payload.extend_from_slice(&[0, 0, 0x23, 0, 0, 0, 0, 0, 0]);
        let mut frame = vec![b'$', b'M', b'>', payload.len() as u8, MSP_STATUS];
        let checksum = payload
            .iter()
            .fold(payload.len() as u8 ^ MSP_STATUS, |c, b| c ^ b);
        frame.extend_from_slice(&payload);
        frame.push(checksum);
        frame
    }

    /// A stand-in for the firmware's MSP port on an ephemeral port: it answers each request
    /// with `before` until `switch_after` has passed since the connection, then with `after`,
    /// each answer in two writes (as TCP may deliver it).
    fn firmware(before: Vec<u8>, switch_after: Duration, after: Vec<u8>) -> TcpStream {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let address = listener.local_addr().unwrap();
        std::thread::spawn(move || {
            let (mut conn, _) = listener.accept().unwrap();
            let connected = Instant::now();
            let mut request = [0u8; 6];
            while conn.read_exact(&mut request).is_ok() {
                assert_eq!(request, STATUS_REQUEST);
                let answer = if connected.elapsed() < switch_after {
                    &before
                } else {
                    &after
                };
                let (a, b) = answer.split_at(answer.len() / 2);
                let _ = conn.write_all(a);
                let _ = conn.write_all(b);
            }
        });
        TcpStream::connect(address).unwrap()
    }

    #[test]
    fn the_period_is_read_once_the_flight_loop_runs() {
        // Zero while the PID task has not run, then its period.
        let mut port = firmware(
            status_answer(0),
            Duration::from_millis(400),
            status_answer(110),
        );
        let asked = Instant::now();
        let period = flight_loop_period_us(&mut port, Duration::from_secs(5)).unwrap();
        assert_eq!(period, Some(110));
        assert!(asked.elapsed() >= Duration::from_millis(400));
    }

    #[test]
    fn a_flight_loop_that_never_runs_is_reported() {
        let mut port = firmware(status_answer(0), Duration::MAX, Vec::new());
        let asked = Instant::now();
        let period = flight_loop_period_us(&mut port, Duration::from_millis(500)).unwrap();
        assert_eq!(period, None);
        assert!(asked.elapsed() >= Duration::from_millis(500));
    }

    #[test]
    fn bytes_that_are_not_a_status_answer_are_not_taken_for_one() {
        // The CLI's prompt, then an answer to another command with a payload that would read
        // as a period.
        let mut other = vec![b'$', b'M', b'>', 2, 1, 0x6e, 0, 0];
        other.splice(0..0, b"\r\n# ".iter().copied());
        let mut port = firmware(other, Duration::MAX, Vec::new());
        let period = flight_loop_period_us(&mut port, Duration::from_millis(400)).unwrap();
        assert_eq!(period, None);
    }

    #[test]
    fn an_answer_split_anywhere_is_put_together() {
        let answer = status_answer(250);
        for cut in 0..answer.len() {
            let mut received = answer[..cut].to_vec();
            let first = take_status_period(&mut received);
            received.extend_from_slice(&answer[cut..]);
            assert_eq!(
                first.or(take_status_period(&mut received)),
                Some(250),
                "{cut}"
            );
        }
    }
}
