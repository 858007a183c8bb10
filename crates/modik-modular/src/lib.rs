#![doc = include_str!("../README.md")]

mod catalog;
mod configuration;
mod error;
mod module;
mod ops;
mod placement;
mod planar;
mod poses;
mod robot;
mod run;
mod simple;
mod split;

pub use catalog::{Catalog, CatalogDescription, SlotDescription};
pub use configuration::{
    Configuration, Configurations, LabelStyle, configuration_count, enumeration_index,
};
pub use error::{Error, Format, Location, Result};
pub use module::{
    MAX_INERTIA_KG_M2, MAX_MASS_KG, Module, ModuleDescription, ModuleJoint, ModuleKind,
};
pub use ops::{OpCount, ReferenceOperations, StepOperations};
pub use placement::{Placed, Placement};
pub use planar::{follow_planar, planar_applies};
pub use poses::simple_robot_poses;
pub use robot::ModularRobot;
pub use run::{Aim, ConfigurationRun, JointJump, JointStart, JointTrajectory};
pub use simple::{
    BranchRule, IkStep, SimpleIkMap, SimpleIkSettings, StepStatus, follow_simple, ik_step,
    simple_ik, simple_ik_applies,
};
