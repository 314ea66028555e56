//! What the CLI's end-to-end tests share: running the binary, its output,
//! the example scenes, and the one rule for a missing GPU adapter.
//! (Each test file uses its own part of it.)
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use speculum_test_kit::{Need, repo, unavailable};

/// `speculum ARGS`, with `configure` applied to the command first.
pub fn speculum_with(args: &[&str], configure: impl FnOnce(&mut Command)) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_speculum"));
    command.args(args);
    configure(&mut command);
    command.output().expect("run speculum")
}

/// `speculum ARGS`.
pub fn speculum(args: &[&str]) -> Output {
    speculum_with(args, |_| {})
}

/// Its stderr, as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Its stdout, as text, after checking that it succeeded.
pub fn stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", stderr(o));
    String::from_utf8(o.stdout.clone()).expect("UTF-8")
}

/// The example scene `scenes/NAME`, as an argument.
pub fn scene_path(name: &str) -> String {
    repo("scenes").join(name).display().to_string()
}

/// Writes `text` to `dir/name`.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Whether `out` failed for want of a GPU adapter, which skips `test`
/// (and fails it where a GPU is required: [`Need::Gpu`]).
pub fn skipped_without_gpu(test: &str, out: &Output) -> bool {
    if out.status.success() || !stderr(out).contains("no GPU adapter") {
        return false;
    }
    unavailable(Need::Gpu, test, stderr(out));
    true
}
