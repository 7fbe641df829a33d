//! [`BetaflightSitl`]: the firmware's SITL binary as a child process, configured through its own
//! CLI (TCP 5761, UART1) before it flies.

use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The firmware's CLI and MSP port (its UART1).
pub const CLI_PORT: u16 = 5761;

/// Starts of the firmware [`BetaflightSitl::start`] makes before it gives up on a flight loop
/// that never runs.
const BOOTS: u32 = 3;

/// Why the firmware could not be started or configured.
#[derive(Debug, thiserror::Error)]
pub enum FirmwareError {
    /// The binary could not be run.
    #[error("cannot run the Betaflight SITL binary {binary}: {source}")]
    Spawn {
        /// The binary.
        binary: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// Its CLI port never opened, or the firmware never answered a command.
    #[error("Betaflight SITL ({binary}): {what}")]
    Unresponsive {
        /// The binary.
        binary: PathBuf,
        /// What did not happen.
        what: String,
    },
    /// The firmware refused a line of the configuration.
    #[error("{file}:{line}: Betaflight's CLI refused `{command}`: {answer}")]
    Refused {
        /// The configuration file.
        file: PathBuf,
        /// The line, 1-based.
        line: usize,
        /// The command.
        command: String,
        /// What the firmware said.
        answer: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
}

/// A running Betaflight SITL, killed when dropped. It keeps its configuration in `eeprom.bin`
/// in its working directory.
#[derive(Debug)]
pub struct BetaflightSitl {
    binary: PathBuf,
    child: Child,
    boots: u32,
}

impl BetaflightSitl {
    /// Starts `binary` in `workdir` and waits until its flight loop runs: its CLI port accepts
    /// a connection (up to 10 s) and its `MSP_STATUS` reports a PID period (up to 5 s). A
    /// firmware whose flight loop never started (a race in the SITL's scheduler at boot, about
    /// one start in fifteen here: docs/firmware-in-the-loop.md) is killed and started again, up
    /// to three starts in all ([`Self::boots`]).
    ///
    /// # Errors
    /// [`FirmwareError::Spawn`] or [`FirmwareError::Unresponsive`].
    pub fn start(binary: &Path, workdir: &Path) -> Result<Self, FirmwareError> {
        let within = Duration::from_secs(5);
        for boot in 1..=BOOTS {
            let mut sitl = Self::spawn(binary, workdir)?;
            let mut port = sitl.connect(Duration::from_secs(10))?;
            match super::msp::flight_loop_period_us(&mut port, within) {
                Ok(Some(_)) => {
                    sitl.boots = boot;
                    return Ok(sitl);
                }
                // This side closes first (its port waits out TIME_WAIT, not the firmware's),
                // then the firmware is killed and started again.
                Ok(None) if boot < BOOTS => drop(port),
                Ok(None) => {
                    return Err(sitl.unresponsive(format!(
                        "its flight loop never ran (MSP_STATUS reported no PID period within \
                         {within:?}) in {BOOTS} starts"
                    )));
                }
                Err(e) => return Err(sitl.unresponsive(format!("its MSP port {CLI_PORT}: {e}"))),
            }
        }
        unreachable!("the last start returns")
    }

    /// How many starts it took until the firmware's flight loop ran (1 unless it stalled at
    /// boot).
    pub fn boots(&self) -> u32 {
        self.boots
    }

    fn spawn(binary: &Path, workdir: &Path) -> Result<Self, FirmwareError> {
        let log = std::fs::File::create(workdir.join("sitl.log")).map_err(|source| {
            FirmwareError::Io {
                path: workdir.join("sitl.log"),
                source,
            }
        })?;
        let child = Command::new(binary)
            .current_dir(workdir)
            .stdin(Stdio::null())
            .stdout(log)
            .stderr(Stdio::null())
            .spawn()
            .map_err(|source| FirmwareError::Spawn {
                binary: binary.to_path_buf(),
                source,
            })?;
        Ok(Self {
            binary: binary.to_path_buf(),
            child,
            boots: 1,
        })
    }

    /// Writes `config` (one CLI command per line; `#` starts a comment) into a fresh
    /// `eeprom.bin` in `workdir`: starts the firmware, enters its CLI, sends each command
    /// (refused ones are errors naming the file and line), saves — which ends the process — and
    /// waits for it to exit.
    ///
    /// # Errors
    /// [`FirmwareError`].
    pub fn configure(
        binary: &Path,
        workdir: &Path,
        config_file: &Path,
    ) -> Result<(), FirmwareError> {
        let text = std::fs::read_to_string(config_file).map_err(|source| FirmwareError::Io {
            path: config_file.to_path_buf(),
            source,
        })?;
        let eeprom = workdir.join("eeprom.bin");
        if eeprom.exists() {
            std::fs::remove_file(&eeprom).map_err(|source| FirmwareError::Io {
                path: eeprom.clone(),
                source,
            })?;
        }
        let mut sitl = Self::spawn(binary, workdir)?;
        let mut cli = sitl.connect(Duration::from_secs(10))?;
        cli.write_all(b"#").map_err(|e| sitl.unresponsive(e))?;
        sitl.read_prompt(&mut cli)?;
        for (k, raw) in text.lines().enumerate() {
            let command = raw.split('#').next().unwrap_or("").trim();
            if command.is_empty() {
                continue;
            }
            cli.write_all(format!("{command}\r\n").as_bytes())
                .map_err(|e| sitl.unresponsive(e))?;
            let answer = sitl.read_prompt(&mut cli)?;
            let lower = answer.to_ascii_lowercase();
            if lower.contains("invalid") || lower.contains("unknown") || lower.contains("error") {
                return Err(FirmwareError::Refused {
                    file: config_file.to_path_buf(),
                    line: k + 1,
                    command: command.to_string(),
                    answer: answer.trim().replace("\r\n", " / "),
                });
            }
        }
        cli.write_all(b"save\r\n")
            .map_err(|e| sitl.unresponsive(e))?;
        let deadline = Instant::now() + Duration::from_secs(10);
        while Instant::now() < deadline {
            if let Ok(Some(_)) = sitl.child.try_wait() {
                return Ok(());
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        Err(sitl.unresponsive("it did not exit after `save`"))
    }

    /// How the process ended, if it has (a firmware that crashed mid-run shows here).
    pub fn exit_status(&mut self) -> Option<std::process::ExitStatus> {
        self.child.try_wait().ok().flatten()
    }

    fn unresponsive(&self, what: impl std::fmt::Display) -> FirmwareError {
        FirmwareError::Unresponsive {
            binary: self.binary.clone(),
            what: what.to_string(),
        }
    }

    fn connect(&mut self, within: Duration) -> Result<TcpStream, FirmwareError> {
        let address = SocketAddr::from(([127, 0, 0, 1], CLI_PORT));
        let deadline = Instant::now() + within;
        loop {
            if let Ok(Some(status)) = self.child.try_wait() {
                return Err(self.unresponsive(format!("it exited ({status}) while starting")));
            }
            match TcpStream::connect_timeout(&address, Duration::from_millis(200)) {
                Ok(stream) => {
                    let _ = stream.set_read_timeout(Some(Duration::from_secs(3)));
                    return Ok(stream);
                }
                Err(_) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(50));
                }
                Err(e) => {
                    return Err(self.unresponsive(format!(
                        "its CLI port {CLI_PORT} did not open within {within:?}: {e}"
                    )));
                }
            }
        }
    }

    /// Reads until the CLI's prompt (`\n# `).
    fn read_prompt(&self, cli: &mut TcpStream) -> Result<String, FirmwareError> {
        let mut answer = Vec::new();
        let mut buffer = [0u8; 4096];
        loop {
            let n = cli
                .read(&mut buffer)
                .map_err(|e| self.unresponsive(format!("its CLI did not answer: {e}")))?;
            if n == 0 {
                return Err(self.unresponsive("its CLI closed the connection"));
            }
            answer.extend_from_slice(&buffer[..n]);
            if answer.ends_with(b"\n# ") {
                return Ok(String::from_utf8_lossy(&answer).into_owned());
            }
        }
    }
}

impl Drop for BetaflightSitl {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
