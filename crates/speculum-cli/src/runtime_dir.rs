//! A private `XDG_RUNTIME_DIR` for the GPU drivers, so that a successful
//! `speculum render` prints nothing that looks like an error.
//!
//! Mesa's drivers (lavapipe, llvmpipe) print `error: XDG_RUNTIME_DIR is
//! invalid or not set in the environment.` when the variable is unset or
//! empty, although nothing fails. A command that starts a driver is
//! therefore run again, before any driver starts, as a child process with
//! the variable pointing at a folder of its own (mode 0700, removed when
//! the child ends), its exit status passed on:
//!
//! ```text
//! XDG_RUNTIME_DIR usable (an absolute path to a folder)   run here, as is
//! otherwise                                               run `speculum ARGS...` again with
//!                                                         XDG_RUNTIME_DIR=<private folder>
//! ```
//!
//! Setting the variable in this process instead would need `unsafe`
//! (`std::env::set_var` races with other threads reading the environment),
//! which the workspace forbids. If the folder cannot be made or the binary
//! cannot be run again, the command runs here with the driver's noise.
//! Killed by a signal (Ctrl-C), the parent leaves the empty folder in the
//! temporary directory.

use std::ffi::OsStr;
use std::path::Path;
use std::process::{Command, ExitCode};

/// Set in the child, so that it never runs itself again.
const CHILD_ENV: &str = "SPECULUM_PRIVATE_RUNTIME_DIR";

/// Whether `value` is a runtime folder the drivers accept: an absolute
/// path to an existing folder.
pub(crate) fn usable(value: Option<&OsStr>) -> bool {
    value.is_some_and(|v| {
        let path = Path::new(v);
        path.is_absolute() && path.is_dir()
    })
}

/// Runs this command again with a private runtime folder when the
/// environment has no usable one; `None` to run it here (the folder is
/// fine, this is the child already, or the child could not start).
pub(crate) fn rerun_if_needed() -> Option<ExitCode> {
    if !cfg!(unix)
        || std::env::var_os(CHILD_ENV).is_some()
        || usable(std::env::var_os("XDG_RUNTIME_DIR").as_deref())
    {
        return None;
    }
    let folder = private_folder()?;
    let exe = std::env::current_exe().ok()?;
    let status = Command::new(exe)
        .args(std::env::args_os().skip(1))
        .env("XDG_RUNTIME_DIR", folder.path())
        .env(CHILD_ENV, "1")
        .status()
        .ok()?;
    drop(folder);
    Some(match status.code() {
        Some(0) => ExitCode::SUCCESS,
        Some(code) => ExitCode::from(u8::try_from(code).unwrap_or(1)),
        None => killed_by(&status),
    })
}

/// The exit status a shell gives a child killed by a signal: 128 + the
/// signal's number (139 for a segmentation fault).
fn killed_by(status: &std::process::ExitStatus) -> ExitCode {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            return ExitCode::from(u8::try_from(128 + signal).unwrap_or(1));
        }
    }
    let _ = status;
    ExitCode::FAILURE
}

/// A new folder in the temporary directory that only this user may enter
/// (0700), removed when dropped.
fn private_folder() -> Option<tempfile::TempDir> {
    let mut builder = tempfile::Builder::new();
    builder.prefix("speculum-runtime-");
    // Made 0700 in the one call that creates it: never open to others.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o700));
    }
    builder.tempdir().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_an_absolute_folder_is_usable() {
        let dir = tempfile::tempdir().unwrap();
        assert!(usable(Some(dir.path().as_os_str())));
        assert!(!usable(None));
        assert!(!usable(Some(OsStr::new(""))));
        assert!(!usable(Some(OsStr::new("relative/dir"))));
        let file = dir.path().join("file");
        std::fs::write(&file, b"").unwrap();
        assert!(!usable(Some(file.as_os_str())));
        assert!(!usable(Some(dir.path().join("missing").as_os_str())));
    }

    #[cfg(unix)]
    #[test]
    fn the_private_folder_is_the_users_alone() {
        use std::os::unix::fs::PermissionsExt;
        let folder = private_folder().unwrap();
        let mode = std::fs::metadata(folder.path())
            .unwrap()
            .permissions()
            .mode();
        assert_eq!(mode & 0o777, 0o700);
        assert!(usable(Some(folder.path().as_os_str())));
        let path = folder.path().to_path_buf();
        drop(folder);
        assert!(!path.exists(), "removed when dropped");
    }
}
