#![doc = include_str!("../README.md")]

mod assembly;
mod database;
mod error;
mod science2019;

pub use assembly::{Assembly, Frame, FrameKind, connection};
pub use database::{
    Body, Connector, ConnectorRef, Database, Gender, Header, Joint, JointType, Limits, Module,
    POSE_TOLERANCE,
};
pub use error::{Error, Place, Result};
pub use science2019::{ModuleRole, Science2019, Science2019Options, role};
