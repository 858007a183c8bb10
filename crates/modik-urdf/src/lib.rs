#![doc = include_str!("../README.md")]

mod error;
mod export;
mod import;
mod scan;
mod timor;

pub use error::{Error, Result};
pub use export::{PRISMATIC_UNLIMITED_M, export, export_string, urdf_name};
pub use import::{chain_from_robot, chain_from_urdf};
pub use scan::MAX_URDF_DEPTH;
pub use timor::{TIMOR_WORLD_LINK, export_timor, export_timor_string};
pub use urdf_rs;
