//! Robot models: URDF parsing into a validated tree (`urdf`), the serial
//! chain the algorithms run on (`chain`) and the buffers they write into (`data`).

pub(crate) mod chain;
pub(crate) mod data;
pub(crate) mod urdf;

pub use chain::{
    gravity_if, quaternion_w_positive, Body, Chain, ChainOptions, Frame, LimitKind, Payload, STANDARD_GRAVITY,
};
pub use data::Data;
pub use urdf::{Geometry, Joint, JointKind, JointLimit, Link, RobotTree, Shape, TreeStep};
