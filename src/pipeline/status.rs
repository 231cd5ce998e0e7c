//! How an analytic run ended. A run that cannot be done is a status with where
//! and why, never an error or a panic.

use serde::{Deserialize, Serialize};

use crate::kinematics::ik::PathFailure;

/// Where and why inverse kinematics failed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IkFailure {
    /// `pregrasp`, `descend`, a task segment's name, or `retreat`.
    pub phase: String,
    /// Waypoint (or control step) of that phase that did not converge.
    pub waypoint: usize,
    /// Its time (s) from the start of the task, or of the descent or retreat
    /// for those phases: the same moment in `evaluate` (waypoints at the task's
    /// sample rate) and in the simulation (control steps), up to one sample.
    #[serde(default)]
    pub time: f64,
    /// Remaining position error (m); NaN where none was computed.
    pub position_error: f64,
    /// Remaining orientation error (rad); NaN where none was computed.
    pub orientation_error: f64,
    /// What went wrong, in words.
    pub reason: String,
}

impl IkFailure {
    /// A path solve that stopped in `phase`.
    #[must_use]
    pub fn on_path(phase: &str, f: PathFailure, times: &[f64]) -> IkFailure {
        IkFailure {
            phase: phase.to_string(),
            waypoint: f.waypoint,
            time: times.get(f.waypoint).copied().unwrap_or(f64::NAN),
            position_error: f.position_error,
            orientation_error: f.orientation_error,
            reason: f.reason,
        }
    }

    /// One line: where and why.
    #[must_use]
    pub fn describe(&self) -> String {
        format!(
            "ik_failed in {} at t = {:.3} s (waypoint {}): {} (residual {:.3e} m, {:.3e} rad)",
            self.phase, self.time, self.waypoint, self.reason, self.position_error, self.orientation_error
        )
    }
}

/// Why a path could not be planned: IK failed, or the run was interrupted.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanFailure {
    /// IK did not converge.
    Ik(IkFailure),
    /// Ctrl-C or SIGTERM stopped the solve.
    Interrupted,
}

impl PlanFailure {
    /// A path solve over `times` that stopped in `phase`, failed or interrupted.
    #[must_use]
    pub fn on_path(phase: &str, f: PathFailure, times: &[f64]) -> PlanFailure {
        if f.interrupted {
            PlanFailure::Interrupted
        } else {
            PlanFailure::Ik(IkFailure::on_path(phase, f, times))
        }
    }
}

impl From<PlanFailure> for RunStatus {
    fn from(f: PlanFailure) -> RunStatus {
        match f {
            PlanFailure::Ik(f) => RunStatus::IkFailed(f),
            PlanFailure::Interrupted => RunStatus::Interrupted,
        }
    }
}

/// How an analytic run ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum RunStatus {
    /// Every waypoint converged within the joint limits.
    Ok,
    /// IK did not converge: in a phase (pregrasp, descend, or a task segment) at a waypoint.
    IkFailed(IkFailure),
    /// The path leaves a joint's limits.
    JointLimit {
        /// Task segment where it happens.
        phase: String,
        /// First waypoint outside the limits.
        waypoint: usize,
        /// The joint.
        joint: String,
        /// Its value there (rad or m).
        value: f64,
        /// Its URDF lower limit.
        lower: f64,
        /// Its URDF upper limit.
        upper: f64,
    },
    /// Not run, or stopped: the command was interrupted (Ctrl-C, SIGTERM).
    Interrupted,
}

impl RunStatus {
    /// The status's name in reports: `ok`, `ik_failed`, `joint_limit`, `interrupted`.
    #[must_use]
    pub fn label(&self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::IkFailed(_) => "ik_failed",
            RunStatus::JointLimit { .. } => "joint_limit",
            RunStatus::Interrupted => "interrupted",
        }
    }

    /// One line: where and why.
    #[must_use]
    pub fn describe(&self) -> String {
        match self {
            RunStatus::Ok => "ok".into(),
            RunStatus::IkFailed(f) => f.describe(),
            RunStatus::JointLimit { phase, waypoint, joint, value, lower, upper } => {
                format!("joint_limit in {phase} at waypoint {waypoint}: {joint} = {value:.4} rad outside [{lower}, {upper}]")
            }
            RunStatus::Interrupted => "interrupted before it finished".into(),
        }
    }
}
