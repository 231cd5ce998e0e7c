//! Forward kinematics and Jacobians.

pub(crate) mod fk;
pub mod ik;
pub(crate) mod jacobian;

pub use fk::{forward_kinematics, frame_placement};
pub use jacobian::{frame_jacobian, frame_jacobian_time_variation, ReferenceFrame};
