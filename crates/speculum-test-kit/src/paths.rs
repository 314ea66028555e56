//! Files of the repository, named from its root.

use std::path::PathBuf;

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

/// `target/test-output/`, created: where tests write the images they
/// produce (actual, expected and difference images of a failed
/// comparison). `None` when it cannot be created (the tests go on).
pub fn output_dir() -> Option<PathBuf> {
    let dir = root().join("target/test-output");
    std::fs::create_dir_all(&dir).ok().map(|()| dir)
}
