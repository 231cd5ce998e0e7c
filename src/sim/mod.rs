//! The simulated pick and place: the joint references of every control step
//! ([`references`]) and one run of them under computed-torque control in the
//! physics engine ([`crate::engine`]), logged and compared with the analytic
//! core ([`run`]); the fingers, model and slip of a friction grasp ([`grip`]).

pub mod grip;
pub mod references;
pub mod run;

pub use grip::{FrictionSettings, GripStep};
pub use run::{scene_props, simulate_run, SimOptions, SimResult, SimStatus, SimSummary, StepLog, TorqueTrace};
