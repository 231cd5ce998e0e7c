//! The way to the grasp, shared by the analytic pipeline and the simulation:
//! IK from the start posture to the pre-grasp, then the straight descent along
//! the approach axis by the redundancy-resolution flow.

use crate::kinematics::ik::{follow_path, solve_pose_or_diagnose, FlowOptions, JointTrajectory, PathProblem};
use crate::model::Data;
use crate::pipeline::setup::Setup;
use crate::pipeline::status::{IkFailure, PlanFailure};
use crate::planning::{Grasp, LinePath, TimeLaw};

/// The pre-grasp posture and the descent's joint trajectory.
#[derive(Clone, Debug)]
pub struct Approach {
    /// Posture at the pre-grasp pose.
    pub q_pregrasp: Vec<f64>,
    /// q, v, a along the descent from the pre-grasp to the grasp.
    pub descent: JointTrajectory,
}

impl Approach {
    /// The posture at the grasp: the end of the descent.
    #[must_use]
    pub fn q_grasp(&self) -> &[f64] {
        self.descent.last_q().unwrap_or(&self.q_pregrasp)
    }
}

impl Setup {
    /// The scene's flow options, stopped by Ctrl-C and SIGTERM ([`crate::pipeline::interrupt`]).
    #[must_use]
    pub fn flow_options(&self) -> FlowOptions {
        FlowOptions { stop: Some(crate::pipeline::interrupt::requested), ..self.scene.ik.flow_options() }
    }

    /// The straight descent of the tool from the pre-grasp to the grasp.
    #[must_use]
    pub fn descent(&self, grasp: &Grasp) -> LinePath {
        let x = self.scene.object.base_from_object;
        LinePath {
            from: x * grasp.object_from_pregrasp,
            to: x * grasp.object_from_grasp,
            duration: self.scene.timing.descend,
            time_law: TimeLaw::MinimumJerk,
        }
    }

    /// IK from the start posture to the pre-grasp, then the straight descent to the
    /// grasp by the redundancy flow `flow` sampled at `rate` (per second). The
    /// analytic pipeline and the simulation both start the task from its end.
    pub fn approach(&self, grasp: &Grasp, rate: f64, flow: FlowOptions) -> Result<Approach, PlanFailure> {
        let mut data = Data::new(&self.chain);
        let ik = &self.scene.ik;
        let target = self.scene.object.base_from_object * grasp.object_from_pregrasp;
        let pre = solve_pose_or_diagnose(&self.chain, &mut data, self.frame, &target, &self.q_start, &self.q_start, ik)
            .map_err(|(best, why)| {
                PlanFailure::Ik(IkFailure {
                    phase: "pregrasp".into(),
                    waypoint: 0,
                    time: 0.0,
                    position_error: best.position_error,
                    orientation_error: best.orientation_error,
                    reason: format!("no solution within {} iterations: {}", ik.max_iterations, why.describe()),
                })
            })?;
        let line = self.descent(grasp);
        let times = line.times(rate);
        let problem = PathProblem { frame: self.frame, path: &line, times: &times, q0: &pre.q, q_rest: &self.q_start };
        let descent = follow_path(&self.chain, &mut data, &problem, flow)
            .map_err(|f| PlanFailure::on_path("descend", f, &times))?;
        Ok(Approach { q_pregrasp: pre.q, descent })
    }
}
