//! The adapter to the physics engine (rapier3d-f64, parry3d-f64): the world of
//! arm, table and object built from a [`crate::model::Chain`] (`world`), how
//! joint torques enter it (`actuation`), box contact queries for the
//! feasibility filter (`contact`), and the one place where the engine's glam
//! types meet nalgebra (`convert`). rapier, parry and glam types appear only
//! here. The simulated pick and place that drives it is [`crate::sim`].

pub(crate) mod actuation;
pub(crate) mod contact;
pub(crate) mod convert;
pub(crate) mod fingers;
pub mod solid;
pub(crate) mod world;

pub use fingers::{FingerSpec, PadForce};
pub use world::{Props, SimWorld, WorldOptions};
