#![doc = include_str!("../README.md")]

mod error;
mod transport;

pub use error::{Error, Result};
pub use transport::{RobotAlongPath, measured_error, transported_error};
