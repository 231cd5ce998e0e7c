//! Joint references of a simulated pick and place, one per control step:
//! start -> pre-grasp (minimum jerk in joint space) -> straight descent -> hold
//! (grasp) -> the task -> hold (release) -> straight retreat along the approach
//! axis. The descent, task and retreat come from the same redundancy-resolution
//! flow as the analytic pipeline, sampled at the control rate. The flow's
//! substeps there are as many as keep each substep no longer than the analytic
//! plan's (one at 1 kHz against the paper tasks' 2 per 20 ms): the control rate's
//! waypoints are already closer together than the plan's substeps.

use crate::kinematics::frame_placement;
use crate::kinematics::ik::{follow_path, FlowOptions, JointTrajectory, PathProblem};
use crate::model::Data;
use crate::pipeline::{PlanFailure, Setup};
use crate::planning::{sample_times, Grasp, GraspPath, LinePath, Task, TimeLaw};

/// The reference of one control step.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Index into [`References::phases`].
    pub phase: usize,
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub v: Vec<f64>,
    /// Joint accelerations.
    pub a: Vec<f64>,
}

/// Every control step's reference and where the phases change.
#[derive(Clone, Debug)]
pub struct References {
    /// Phase names: approach, descend, grasp, the task's segments, release, retreat.
    pub phases: Vec<String>,
    /// One reference per control step.
    pub steps: Vec<Reference>,
    /// First step of the descent (the pads touch the object from here on).
    pub descent_start: usize,
    /// First step of the grasp hold (the object is attached here).
    pub grasp_start: usize,
    /// First step of the task.
    pub task_start: usize,
    /// First step of the release hold (the object is let go here).
    pub release_start: usize,
}

impl References {
    /// Whether step `k` is one of the task's (from [`References::task_start`] up
    /// to the release's first step): where the object's path and its slip in the
    /// hand are measured.
    #[must_use]
    pub fn in_task(&self, k: usize) -> bool {
        (self.task_start..self.release_start).contains(&k)
    }
}

fn push_trajectory(steps: &mut Vec<Reference>, phase: usize, t: &JointTrajectory, keep_last: bool) {
    let m = t.len() - usize::from(!keep_last);
    for k in 0..m {
        steps.push(Reference { phase, q: t.q(k).to_vec(), v: t.v(k).to_vec(), a: t.a(k).to_vec() });
    }
}

fn push_hold(steps: &mut Vec<Reference>, phase: usize, q: &[f64], count: usize) {
    let zeros = vec![0.0; q.len()];
    for _ in 0..count {
        steps.push(Reference { phase, q: q.to_vec(), v: zeros.clone(), a: zeros.clone() });
    }
}

/// The flow at the control rate: `plan.substeps` per `1/plan_rate` s becomes
/// the fewest substeps per `dt` that are no longer (at least 1, at most the plan's).
fn reference_flow(plan: FlowOptions, plan_rate: f64, dt: f64) -> FlowOptions {
    let needed = (plan.substeps as f64 * plan_rate * dt).ceil();
    let substeps = if needed.is_finite() { (needed as usize).clamp(1, plan.substeps.max(1)) } else { plan.substeps };
    FlowOptions { substeps, ..plan }
}

/// Joint references at every control step of `dt` (s), or where planning failed.
pub fn references(setup: &Setup, task: &Task, grasp: &Grasp, dt: f64) -> Result<References, PlanFailure> {
    let chain = &setup.chain;
    let mut data = Data::new(chain);
    let timing = &setup.scene.timing;
    let rate = 1.0 / dt;
    let opts = reference_flow(setup.flow_options(), task.sample_rate, dt);
    let mut phases: Vec<String> = vec!["approach".into(), "descend".into(), "grasp".into()];
    phases.extend(task.phases().into_iter().map(|p| p.name));
    phases.extend(["release".to_string(), "retreat".to_string()]);
    let (release_phase, retreat_phase) = (phases.len() - 2, phases.len() - 1);
    let mut steps = Vec::new();
    let approach = setup.approach(grasp, rate, opts)?;

    // Approach: minimum jerk in joint space from the start posture to the pre-grasp.
    let d: Vec<f64> = approach.q_pregrasp.iter().zip(&setup.q_start).map(|(a, b)| a - b).collect();
    for k in 0..(timing.approach * rate).round() as usize {
        let (s, ds, dds) = TimeLaw::MinimumJerk.eval(k as f64 * dt, timing.approach);
        steps.push(Reference {
            phase: 0,
            q: setup.q_start.iter().zip(&d).map(|(q, d)| q + d * s).collect(),
            v: d.iter().map(|d| d * ds).collect(),
            a: d.iter().map(|d| d * dds).collect(),
        });
    }
    let descent_start = steps.len();
    push_trajectory(&mut steps, 1, &approach.descent, false);
    let q_grasp = approach.q_grasp();
    let grasp_start = steps.len();
    let hold = (timing.hold * rate).round() as usize;
    push_hold(&mut steps, 2, q_grasp, hold);

    let task_start = steps.len();
    let path = GraspPath::new(task, &setup.scene.object, grasp.object_from_grasp);
    let times = sample_times(task.duration(), rate);
    let problem = PathProblem { frame: setup.frame, path: &path, times: &times, q0: q_grasp, q_rest: &setup.q_start };
    let tt = follow_path(chain, &mut data, &problem, opts)
        .map_err(|f| PlanFailure::on_path(task.phase_name(path.at(times[f.waypoint]).segment), f, &times))?;
    for (k, &t) in times.iter().enumerate().take(times.len() - 1) {
        steps.push(Reference {
            phase: 3 + path.at(t).segment,
            q: tt.q(k).to_vec(),
            v: tt.v(k).to_vec(),
            a: tt.a(k).to_vec(),
        });
    }
    let q_place = tt.last_q().map(<[f64]>::to_vec).unwrap_or_default();
    let release_start = steps.len();
    push_hold(&mut steps, release_phase, &q_place, hold);

    // Back out along the approach axis (tool −z), the way the gripper came in.
    let from = frame_placement(chain, &mut data, &q_place, setup.frame);
    let to = from * nalgebra::Translation3::new(0.0, 0.0, -setup.scene.pregrasp_height);
    let retreat = LinePath { from, to, duration: timing.retreat, time_law: TimeLaw::MinimumJerk };
    let times = sample_times(retreat.duration, rate);
    let problem =
        PathProblem { frame: setup.frame, path: &retreat, times: &times, q0: &q_place, q_rest: &setup.q_start };
    let r = follow_path(chain, &mut data, &problem, opts).map_err(|f| PlanFailure::on_path("retreat", f, &times))?;
    push_trajectory(&mut steps, retreat_phase, &r, true);
    Ok(References { phases, steps, descent_start, grasp_start, task_start, release_start })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::ik::Integrator;

    /// At the control rate the flow takes the fewest substeps per control step
    /// that are each no longer than one of the plan's substeps, found here by a
    /// search over the counts, not by the module's formula; between 1 and the
    /// plan's count, and every other setting as the plan has it.
    #[test]
    fn the_control_rate_flow_takes_the_fewest_substeps_no_longer_than_the_plans() {
        fn never() -> bool {
            false
        }
        // (plan substeps, plan rate in Hz, control step in s): none on a boundary,
        // where the ceiling would turn on the last bit.
        // By hand: dt / (1 / (rate * substeps)) rounded up, then capped: 0.1, 3, 2.4,
        // 1.5, 3.5 and 100 give 1, 2, 3, 2, 4 and 8.
        let cases = [
            (2, 50.0, 1e-3, 1),
            (2, 50.0, 0.03, 2),
            (4, 50.0, 0.012, 3),
            (3, 100.0, 0.005, 2),
            (5, 10.0, 0.07, 4),
            (8, 25.0, 0.5, 8),
        ];
        for (substeps, plan_rate, dt, by_hand) in cases {
            let plan = FlowOptions {
                null_space_gain: 0.3,
                error_gain: 7.0,
                substeps,
                integrator: Integrator::Taylor,
                stop: Some(never),
            };
            let got = reference_flow(plan, plan_rate, dt);
            let longest = 1.0 / (plan_rate * substeps as f64);
            let fewest = (1..=substeps).find(|&n| dt / n as f64 <= longest).unwrap_or(substeps);
            assert_eq!(
                (got.substeps, fewest),
                (by_hand, by_hand),
                "{substeps} substeps at {plan_rate} Hz, control step {dt} s"
            );
            assert_eq!((got.null_space_gain, got.error_gain, got.integrator), (0.3, 7.0, Integrator::Taylor));
            assert!(got.stop.is_some());
        }
        // 1 kHz control against the paper tasks' 2 substeps per 20 ms: one each.
        assert_eq!(reference_flow(FlowOptions::default(), 50.0, 1e-3).substeps, 1);
    }
}
