//! The paper pipeline above the analytic core: the loaded inputs ([`setup`]),
//! the way to the grasp ([`approach`]), one analytic (task, grasp) run
//! ([`run`]) and how it ended ([`status`]), a candidate's feasibility
//! ([`feasibility`]), candidates compared on one task ([`comparison`]), the
//! task x grasp sweep ([`sweep`]), a user's table of joint states ([`states`])
//! and cooperative
//! interruption ([`interrupt`]).

pub mod approach;
pub mod claims;
pub mod comparison;
pub mod feasibility;
pub mod interrupt;
pub mod robust;
pub mod run;
pub mod setup;
pub mod states;
pub mod status;
pub mod sweep;

pub use approach::Approach;
pub use run::{evaluate_run, evaluate_run_with, trapezoid, Detail, RunMetrics, RunResult, WaypointRecord};
pub use setup::{InputSpec, Inputs, Setup};
pub use status::{IkFailure, PlanFailure, RunStatus};
pub use sweep::{evaluate_all, TaskOutcome};
