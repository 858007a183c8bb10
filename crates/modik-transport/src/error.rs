//! The transport crate's error type.

/// What can go wrong when transporting error between robots.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Two per-sample sequences that must align have different lengths.
    #[error("{what} has {found} samples but the path has {expected}")]
    LengthMismatch {
        /// Which sequence.
        what: &'static str,
        /// Number of path samples.
        expected: usize,
        /// Number found.
        found: usize,
    },
    /// A robot was given no poses.
    #[error("a robot along a path needs at least one pose, got none")]
    Empty,
    /// A pose, tool point, path point or error is not finite.
    #[error("{what} at sample {index} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Sample index.
        index: usize,
    },
}

/// Short for `Result<T, modik_transport::Error>`.
pub type Result<T, E = Error> = std::result::Result<T, E>;
