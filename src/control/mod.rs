//! Controllers, pure functions of the model and the state (no simulator types).

pub mod computed_torque;

pub use computed_torque::{ComputedTorque, TorqueCommand};
