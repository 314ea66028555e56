//! Test support for every crate of the speculum workspace (as vello_tests
//! is for vello): one rule for a test that cannot run here, one way to name
//! a repository file, one image type and one comparison with the reference
//! tracer, with one threshold.
//!
//! ```text
//! require   a missing GPU adapter, backend capability, X server or python3: a loud
//!           "SKIPPED: ..." line, or a failure where CI requires it (SPECULUM_REQUIRE_GPU=1,
//!           SPECULUM_REQUIRE_PYTHON=1)
//! paths     repo("scenes/demo.json"), scene_fixture(crate, name) (the crate's tests/scenes/ or
//!           scenes/), output_dir() = target/test-output/
//! xvfb      display(): an X server (Xvfb) for the tests that open real windows
//! compare   an Rgba8Image against the tracer (speculum_scene::compare): the verdict
//!           Agreement::check, the figures printed, actual / expected / difference PNGs
//!           written on failure
//! bench     alternating(): two frames' time ratio measured frame against frame
//! ```
//!
//! Not published: the published crates name it only as a dev-dependency.

pub mod bench;
pub mod compare;
pub mod paths;
pub mod require;
pub mod xvfb;

pub use compare::{check_against, save_comparison};
pub use paths::{output_dir, repo, scene_fixture};
pub use require::{Need, unavailable};
pub use speculum_scene::Rgba8Image;
pub use speculum_scene::compare::{Agreement, Reference};
