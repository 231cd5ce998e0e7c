//! Robot models: URDF parsing into a validated tree ([`urdf`]) and the serial
//! chain the algorithms run on ([`chain`]).

pub mod chain;
pub mod urdf;

pub use chain::{quaternion_w_positive, Body, Chain, ChainOptions, Frame, Payload, STANDARD_GRAVITY};
pub use urdf::{Geometry, Joint, JointKind, Limit, Link, RobotTree, Shape};
