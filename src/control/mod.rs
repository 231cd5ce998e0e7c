//! Controllers, pure functions of the model and the state (no simulator types).

pub(crate) mod computed_torque;

pub use computed_torque::{ComputedTorque, TorqueCommand};
