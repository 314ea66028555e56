//! An X server for the tests that open real windows: Xvfb, started once
//! per test process on a free display number.
//!
//! ```text
//! display()   ":N" of the server started on the first free N in 90..110 (a 1600x1000x24
//!             screen, no TCP), once its socket accepts a connection, or why not (no Xvfb
//!             installed, no free number, no connection within 10 s); the same answer to
//!             every later call of the process
//! ```
//!
//! The server goes with the test process: a shell beside it stops it
//! within a second of the process's end (a test process cannot run
//! destructors at exit). A display number whose lock file names a process
//! that is gone (a server killed without cleaning up) is taken back. A test
//! without a server calls [`crate::unavailable`] with [`crate::Need::Gpu`]
//! (a window a driver presents to is part of that need).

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

/// Whether display `n` is free: no lock file and no socket, or a lock file
/// whose server is gone (then its lock and socket are removed).
fn free(n: u32, socket: &Path) -> bool {
    let lock = PathBuf::from(format!("/tmp/.X{n}-lock"));
    match std::fs::read_to_string(&lock) {
        Ok(text) => {
            let alive = text
                .trim()
                .parse::<u32>()
                .is_ok_and(|pid| Path::new(&format!("/proc/{pid}")).exists());
            if alive {
                return false;
            }
            std::fs::remove_file(&lock).is_ok()
                && (!socket.exists() || std::fs::remove_file(socket).is_ok())
        }
        // A socket without a lock may be another kind of server's: not ours to take.
        Err(_) => !lock.exists() && !socket.exists(),
    }
}

/// Whether `Xvfb` is on the `PATH`.
fn installed() -> bool {
    std::env::var_os("PATH")
        .is_some_and(|path| std::env::split_paths(&path).any(|dir| dir.join("Xvfb").is_file()))
}

fn start() -> Result<String, String> {
    if !installed() {
        return Err("cannot start Xvfb: not on the PATH (apt-get install xvfb)".into());
    }
    for n in 90..110 {
        let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
        if !free(n, &socket) {
            continue;
        }
        // Xvfb, and a watch that stops it once this process (`$1`) is gone.
        let script = format!(
            "Xvfb :{n} -screen 0 1600x1000x24 -nolisten tcp & x=$!; \
             while kill -0 \"$1\" 2>/dev/null && kill -0 $x 2>/dev/null; do sleep 1; done; \
             kill $x 2>/dev/null"
        );
        let child = Command::new("sh")
            .args(["-c", &script, "xvfb-watch"])
            .arg(std::process::id().to_string())
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("cannot start Xvfb: {e}"))?;
        // The watch outlives this handle (see the module docs).
        std::mem::forget(child);
        // Ready once a client can connect: the socket's file appears when
        // the server binds it, a moment before it listens, and a window
        // opened in that moment fails ("Failed to open connection to X
        // server").
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(10) {
            if std::os::unix::net::UnixStream::connect(&socket).is_ok() {
                return Ok(format!(":{n}"));
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        return Err("Xvfb did not accept a connection within 10 s".into());
    }
    Err("no free X display number in :90..:110".into())
}
