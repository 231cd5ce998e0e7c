//! The simulated pick and place: the joint references of every control step
//! ([`references`]) and one run of them under computed-torque control in the
//! physics engine ([`crate::engine`]), logged and compared with the analytic
//! core (`run`); the fingers, model and slip of a friction grasp (`grip`).

pub(crate) mod grip;
pub mod references;
pub(crate) mod run;

pub use grip::{FrictionSettings, GripAgreement, GripStep};
pub use run::{
    scene_props, simulate_feasible, simulate_run, SimOptions, SimResult, SimStatus, SimSummary, StepLog, TorqueTrace,
};
