#![doc = include_str!("../README.md")]

mod angle;
mod axis;
mod chain;
mod error;
mod names;
mod reach;
mod se3;
mod so3;
mod subproblem;

pub use angle::{angle_between, signed_angle};
pub use axis::unit_axis;
pub use chain::{
    Chain, ChainBuilder, ChainDescription, ChainElement, Joint, JointKind, JointLimits,
    MAX_TRANSLATION_M,
};
pub use error::{ChainPart, Error, Result};
pub use names::{UnknownName, parse_name};
pub use reach::{ReachBound, reach_bound_after_m, reach_bound_m};
pub use se3::{
    Pose, Twist, act, adjoint, compose, exp, hat_se3, inverse, log, trans_x, trans_y, trans_z,
    translation, vee_se3,
};
pub use so3::{
    MAX_ROTATION_ANGLE_RAD, exp_so3, hat, log_so3, rot_about, rot_x, rot_y, rot_z, stable_norm, vee,
};
pub use subproblem::{
    AnglePair, Branch, MAX_SUBPROBLEM_COORDINATE, Solution, Subproblem2, Subproblem2Kind,
    subproblem1, subproblem2,
};

pub use nalgebra;
