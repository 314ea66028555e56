//! Files of the repository, named from its root.

use std::path::{Path, PathBuf};

/// The repository's root (two folders above this crate's manifest).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file or folder of the repository, from its root:
/// `repo("scenes/demo.json")`.
///
/// ```
/// assert!(speculum_test_kit::repo("scenes/demo.json").is_file());
/// ```
pub fn repo(relative: &str) -> PathBuf {
    root().join(relative)
}

/// The scene fixture `name`: `tests/scenes/NAME.json` of the crate at
/// `manifest_dir` (its `CARGO_MANIFEST_DIR`), or, for the fixtures shared
/// with the examples (corridor, floor-mirror, mirror-room, ...), the
/// repository's `scenes/NAME.json`, which is kept once.
///
/// ```
/// let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
/// assert!(speculum_test_kit::scene_fixture(dir, "mirror-room").is_file());
/// ```
pub fn scene_fixture(manifest_dir: &Path, name: &str) -> PathBuf {
    let own = manifest_dir
        .join("tests/scenes")
        .join(format!("{name}.json"));
    if own.is_file() {
        own
    } else {
        repo("scenes").join(format!("{name}.json"))
    }
}

/// `target/test-output/`, created: where tests write the images they
/// produce (actual, expected and difference images of a failed
/// comparison). `None` when it cannot be created (the tests go on).
pub fn output_dir() -> Option<PathBuf> {
    let dir = root().join("target/test-output");
    std::fs::create_dir_all(&dir).ok().map(|()| dir)
}
