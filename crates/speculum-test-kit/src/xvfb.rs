//! An X server for the tests that open real windows: Xvfb, started once
//! per test process on a free display number.
//!
//! ```text
//! display()   ":N" of the server started on the first free N in 90..110 (a 1600x1000x24
//!             screen, no TCP), or why not (no Xvfb installed, no free number, no socket
//!             within 10 s); the same answer to every later call of the process
//! ```
//!
//! The server is left running: the test process's end takes it down (Xvfb
//! exits when its parent's session closes in CI; a stray one holds only its
//! display number). A test without one calls [`crate::unavailable`] with
//! [`crate::Need::Gpu`] (a window a driver presents to is part of that
//! need).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The display of this process's X server, started on the first call; or
/// why there is none.
pub fn display() -> Result<String, String> {
    static SERVER: OnceLock<Result<String, String>> = OnceLock::new();
    SERVER.get_or_init(start).clone()
}

fn start() -> Result<String, String> {
    for n in 90..110 {
        let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
        if socket.exists() || Path::new(&format!("/tmp/.X{n}-lock")).exists() {
            continue;
        }
        let child = Command::new("Xvfb")
            .args([
                format!(":{n}"),
                "-screen".into(),
                "0".into(),
                "1600x1000x24".into(),
            ])
            .args(["-nolisten", "tcp"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("cannot start Xvfb: {e}"))?;
        // Left running (see the module docs).
        std::mem::forget(child);
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(10) {
            if socket.exists() {
                return Ok(format!(":{n}"));
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        return Err("Xvfb did not start within 10 s".into());
    }
    Err("no free X display number in :90..:110".into())
}
