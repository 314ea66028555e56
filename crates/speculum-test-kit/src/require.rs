//! The one rule for a test that cannot run here.
//!
//! ```text
//! what the test needs is missing     -> unavailable(need, test, why)
//!   need's variable is "1" (CI)      -> panic: the test fails, naming what is missing
//!   otherwise                        -> "SKIPPED: <test>: <why>" on stderr; the test returns
//! ```
//!
//! `.ci/run` sets both variables: there nothing that Mesa's lavapipe and
//! llvmpipe, Xvfb and python3 provide may be skipped.

use std::fmt::Display;

/// What a test needs that a machine may lack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Need {
    /// A GPU adapter (Vulkan or GL), a capability of one, or a window it
    /// can present to.
    Gpu,
    /// `python3`, for the scripts that write committed files.
    Python,
}

impl Need {
    /// The environment variable that makes the need a requirement.
    pub fn env(self) -> &'static str {
        match self {
            Need::Gpu => "SPECULUM_REQUIRE_GPU",
            Need::Python => "SPECULUM_REQUIRE_PYTHON",
        }
    }

    /// Whether the variable is `1`: a missing need fails the test.
    pub fn required(self) -> bool {
        std::env::var(self.env()).is_ok_and(|v| v.trim() == "1")
    }
}

/// `test` cannot run here because of `why`: a loud skip, or (where
/// [`Need::required`]) a failure.
///
/// # Panics
///
/// When `need` is required: that is the point, the test must fail.
///
/// ```
/// use speculum_test_kit::{Need, unavailable};
/// if !Need::Python.required() {
///     unavailable(Need::Python, "an example", "no python3"); // prints "SKIPPED: ..."
/// }
/// ```
pub fn unavailable(need: Need, test: &str, why: impl Display) {
    if need.required() {
        panic!("{test}: {}=1 but {why}", need.env());
    }
    eprintln!("SKIPPED: {test}: {why}");
}
