//! Physics simulation with rapier3d (f64). rapier and glam types appear only here.

pub mod convert;
pub mod world;

pub use world::{Props, SimWorld, WorldOptions};
