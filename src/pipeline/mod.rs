//! The paper pipeline above the analytic core: the loaded inputs (`setup`),
//! the way to the grasp (`approach`), one analytic (task, grasp) run
//! (`run`) and how it ended (`status`), a candidate's feasibility
//! ([`feasibility`]), candidates compared on one task ([`comparison`]), the
//! task x grasp sweep (`sweep`), a user's table of joint states ([`states`])
//! and cooperative
//! interruption ([`interrupt`]).

pub(crate) mod approach;
pub mod claims;
pub mod comparison;
pub mod feasibility;
pub mod interrupt;
pub mod robust;
pub(crate) mod run;
pub(crate) mod setup;
pub mod states;
pub(crate) mod status;
pub(crate) mod sweep;

pub use approach::Approach;
pub use run::{evaluate_run, evaluate_run_with, trapezoid, Detail, RunMetrics, RunResult, TaskPath, WaypointRecord};
pub use setup::{resolve_grasps, InputSpec, Inputs, Setup};
pub use status::{IkFailure, PlanFailure, RunStatus};
pub use sweep::{evaluate_all, outcomes, TaskOutcome};
