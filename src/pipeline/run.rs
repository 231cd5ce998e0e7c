//! One (task, grasp) run of the paper pipeline, analytically: IK to the
//! pre-grasp and grasp ([`crate::pipeline::approach`]), the grasp-frame path by
//! eq. (GT), the redundancy-resolution flow along it, and the metric integrands
//! with the object attached as payload. Failures are results with a status,
//! never panics.

use crate::metrics::objective::{Norm, Objective, Values};
use nalgebra::Vector6;
use serde::Serialize;

use crate::error::Error;
use crate::kinematics::ik::{follow_path, JointTrajectory, PathProblem};
use crate::metrics::safety::v_max_over;
use crate::metrics::{waypoint_scalars, GripProblem, ObjectMotion};
use crate::model::{Chain, Data, LimitKind};
use crate::pipeline::interrupt;
use crate::pipeline::setup::Setup;
use crate::pipeline::status::{PlanFailure, RunStatus};
use crate::planning::{Grasp, GraspPath, Task, Waypoint};
use crate::spatial::Pose;

/// Everything computed at one waypoint.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct WaypointRecord {
    /// Time since the task started (s).
    pub t: f64,
    /// Path parameter `s = t/T`.
    pub s: f64,
    /// Task segment.
    pub phase: String,
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities.
    pub v: Vec<f64>,
    /// Joint accelerations.
    pub a: Vec<f64>,
    /// Joint torques of arm + object, `RNEA(q, v, a)`.
    pub tau: Vec<f64>,
    /// The grasp (tool) frame in the base frame.
    pub base_from_grasp: Pose,
    /// The object's CoM frame in the base frame.
    pub base_from_object: Pose,
    /// Unit direction ū.
    pub direction: Vector6<f64>,
    /// TOV integrand `a²`.
    pub tov_a2: f64,
    /// TME integrand `τᵀτ` (N²·m²).
    pub effort: f64,
    /// TEM integrand `m_e` (kg).
    pub effective_mass: f64,
    /// The squeeze force the grasp needs here (N); `None` without a grip model.
    pub grip_force_required: Option<f64>,
    /// Speed of the grasp frame's origin (m/s).
    pub speed: f64,
    /// Permissible transient-contact speed for the scene's `[safety]` regions (m/s; +∞ where `m_e` = 0).
    pub v_max: f64,
}

/// Scalar metrics of one run.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct RunMetrics {
    /// `∫ a² ds` (s = t/T, trapezoid rule).
    pub h_tov: f64,
    /// `∫ τᵀτ ds` (N²·m²).
    pub h_tme: f64,
    /// `∫ m_e ds` (kg).
    pub h_tem: f64,
    /// `sqrt(∫ a⁴ ds)`: the L2 norm of the TOV integrand.
    pub l2_tov: f64,
    /// `sqrt(∫ (τᵀτ)² ds)`.
    pub l2_tme: f64,
    /// `sqrt(∫ m_e² ds)`.
    pub l2_tem: f64,
    /// Smallest distance of any joint to a limit along the path (rad).
    pub min_limit_margin: f64,
    /// The joint where `min_limit_margin` occurs.
    pub min_limit_margin_joint: String,
    /// Peak |τ_i| over the path divided by joint i's effort limit.
    pub peak_torque_fraction: Vec<f64>,
    /// Largest squeeze force the grasp needs along the path (N); `None` when the
    /// scene gives no squeeze force and friction.
    pub grip_force_max: Option<f64>,
    /// The squeeze force available over the largest needed (≥ 1: the grasp holds).
    pub grip_margin: Option<f64>,
    /// The task's shortest duration keeping `speed ≤ v_max` everywhere under a
    /// uniform time scaling: `T · max(speed / v_max)` (s).
    pub safe_time: f64,
    /// The smallest `v_max` along the path (m/s).
    pub min_v_max: f64,
}

impl RunMetrics {
    /// Its value of every objective, by `norm` for the paper's three: the
    /// integrals or their L2 norms; the grip load (largest needed squeeze
    /// force over the available one, NaN without a grip model); the shortest
    /// duration within the permissible speed.
    #[must_use]
    pub fn values(&self, norm: Norm) -> Values {
        Values::from_fn(|o| match (o, norm) {
            (Objective::Tov, Norm::Integral) => self.h_tov,
            (Objective::Tme, Norm::Integral) => self.h_tme,
            (Objective::Tem, Norm::Integral) => self.h_tem,
            (Objective::Tov, Norm::L2) => self.l2_tov,
            (Objective::Tme, Norm::L2) => self.l2_tme,
            (Objective::Tem, Norm::L2) => self.l2_tem,
            (Objective::Grip, _) => self.grip_margin.map_or(f64::NAN, |g| 1.0 / g),
            (Objective::SafeTime, _) => self.safe_time,
        })
    }
}

/// Result of one run.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct RunResult {
    /// Task name.
    pub task: String,
    /// Grasp number.
    pub grasp: usize,
    /// The grasp's label (`paper 3`, a dense label, a candidate file's id).
    pub label: String,
    /// How it ended.
    pub status: RunStatus,
    /// Posture at the pre-grasp.
    pub q_pregrasp: Option<Vec<f64>>,
    /// Posture at the grasp.
    pub q_grasp: Option<Vec<f64>>,
    /// The descent from the pre-grasp to the grasp (tool-frame line, empty gripper).
    pub descent: Option<JointTrajectory>,
    /// The task path in compact columns (kept at every [`Detail`]).
    pub task_path: Option<TaskPath>,
    /// Everything at every waypoint (only with [`Detail::Waypoints`]).
    pub waypoints: Vec<WaypointRecord>,
    /// Scalar metrics, when the task path was computed.
    pub metrics: Option<RunMetrics>,
}

/// How much of a run [`evaluate_run_with`] keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detail {
    /// A [`WaypointRecord`] per waypoint (reports, CSVs).
    Waypoints,
    /// The metrics and the compact [`TaskPath`] only: no allocation per waypoint.
    Summary,
}

/// The task path as columns: joint trajectory, torques of arm + object (n per
/// waypoint), grasp-frame poses and task segment per waypoint.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct TaskPath {
    /// q, v, a per waypoint.
    pub trajectory: JointTrajectory,
    /// `RNEA(q, v, a)` of arm + object, n per waypoint (N·m).
    pub tau: Vec<f64>,
    /// The grasp frame in the base frame per waypoint.
    pub base_from_grasp: Vec<Pose>,
    /// Task segment per waypoint.
    pub segment: Vec<usize>,
}

impl TaskPath {
    /// Joint torques at waypoint `k`.
    #[must_use]
    pub fn tau(&self, k: usize) -> &[f64] {
        let n = self.trajectory.n;
        &self.tau[k * n..(k + 1) * n]
    }
}

/// `∫₀¹ f ds` by the trapezoid rule over the samples `(s_k, f_k)`.
#[must_use]
pub fn trapezoid(s: &[f64], f: &[f64]) -> f64 {
    s.windows(2).zip(f.windows(2)).map(|(s, f)| 0.5 * (s[1] - s[0]) * (f[0] + f[1])).sum()
}

/// Run the pipeline for one task and grasp, keeping every waypoint.
pub fn evaluate_run(setup: &Setup, task: &Task, grasp: &Grasp) -> Result<RunResult, Error> {
    evaluate_run_with(setup, task, grasp, Detail::Waypoints)
}

/// Run the pipeline for one task and grasp, keeping `detail`.
pub fn evaluate_run_with(setup: &Setup, task: &Task, grasp: &Grasp, detail: Detail) -> Result<RunResult, Error> {
    let mut result = RunResult {
        task: task.name.clone(),
        grasp: grasp.number,
        label: grasp.label.clone(),
        status: RunStatus::Ok,
        q_pregrasp: None,
        q_grasp: None,
        descent: None,
        task_path: None,
        waypoints: Vec::new(),
        metrics: None,
    };
    if interrupt::requested() {
        result.status = RunStatus::Interrupted;
        return Ok(result);
    }
    let approach = match setup.approach(grasp, task.sample_rate, setup.flow_options()) {
        Ok(a) => a,
        Err(f) => {
            result.status = f.into();
            return Ok(result);
        }
    };
    let q_grasp = approach.q_grasp().to_vec();
    result.q_pregrasp = Some(approach.q_pregrasp);
    result.q_grasp = Some(q_grasp.clone());
    result.descent = Some(approach.descent);

    let path = GraspPath::new(task, &setup.scene.object, grasp.object_from_grasp);
    let wps = path.waypoints();
    let times: Vec<f64> = wps.iter().map(|w| w.t).collect();
    let problem = PathProblem { frame: setup.frame, path: &path, times: &times, q0: &q_grasp, q_rest: &setup.q_start };
    let mut data = Data::new(&setup.chain);
    let traj = match follow_path(&setup.chain, &mut data, &problem, setup.flow_options()) {
        Ok(t) => t,
        Err(f) => {
            let phase = task.phase_name(wps[f.waypoint].segment);
            result.status = PlanFailure::on_path(phase, f, &times).into();
            return Ok(result);
        }
    };
    let loaded = setup.loaded_chain(grasp)?;
    let grip = setup.grip_model(grasp);
    let extras = Extras { grip: grip.as_ref(), safety: &setup.scene.safety };
    let Some(along) = metrics_along(&setup.chain, &loaded, setup.frame, task, &wps, traj, extras, detail) else {
        result.status = RunStatus::Interrupted;
        return Ok(result);
    };
    if let Some(status) = along.violation {
        result.status = status;
    }
    result.metrics = Some(along.metrics);
    result.task_path = Some(along.columns);
    result.waypoints = along.records;
    Ok(result)
}

/// What a run evaluates besides the paper's metrics.
#[derive(Clone, Copy)]
struct Extras<'a> {
    grip: Option<&'a GripProblem>,
    safety: &'a crate::planning::scene::Safety,
}

/// The metric integrands along a solved task path and what they add up to.
struct Along {
    metrics: RunMetrics,
    columns: TaskPath,
    records: Vec<WaypointRecord>,
    /// The first waypoint outside a joint's position limits.
    violation: Option<RunStatus>,
}

/// Evaluate the waypoint bundle of the loaded chain (arm + object) at every
/// waypoint of `traj`; integrate by the trapezoid rule over s. `None` when
/// interrupted (checked at every waypoint). With a grip model, the squeeze
/// force the grasp needs at every waypoint too; the permissible speed of the
/// scene's `[safety]` regions from the effective mass.
#[allow(clippy::too_many_arguments)]
fn metrics_along(
    chain: &Chain,
    loaded: &Chain,
    frame: usize,
    task: &Task,
    wps: &[Waypoint],
    traj: JointTrajectory,
    extras: Extras,
    detail: Detail,
) -> Option<Along> {
    let grip = extras.grip;
    let mut ld = Data::new(loaded);
    let n = chain.nv();
    let len = wps.len();
    let mut margin = (f64::INFINITY, 0usize);
    let mut violation = None;
    let mut peak = vec![0.0f64; n];
    let mut grip_max = 0.0f64;
    let (mut speed_ratio, mut min_v_max) = (0.0f64, f64::INFINITY);
    let (mut s, mut tov, mut tme, mut tem) =
        (Vec::with_capacity(len), Vec::with_capacity(len), Vec::with_capacity(len), Vec::with_capacity(len));
    let mut columns = TaskPath {
        trajectory: JointTrajectory::default(),
        tau: Vec::with_capacity(n * len),
        base_from_grasp: Vec::with_capacity(len),
        segment: Vec::with_capacity(len),
    };
    let mut records = Vec::with_capacity(if detail == Detail::Waypoints { len } else { 0 });
    for (k, w) in wps.iter().enumerate() {
        if interrupt::requested() {
            return None;
        }
        let (q, v, a) = (traj.q(k), traj.v(k), traj.a(k));
        let m = waypoint_scalars(loaded, &mut ld, q, v, a, frame, &w.direction);
        let grip_force = grip.map(|g| {
            let motion = ObjectMotion {
                acceleration: w.object_accel.fixed_rows::<3>(0).into_owned(),
                angular_velocity: w.object_twist.fixed_rows::<3>(3).into_owned(),
                angular_acceleration: w.object_accel.fixed_rows::<3>(3).into_owned(),
            };
            g.required(&w.base_from_object, &motion)
        });
        if let Some(f) = grip_force {
            grip_max = grip_max.max(f);
        }
        let speed = w.twist.fixed_rows::<3>(0).norm();
        let v_max = v_max_over(m.effective_mass, &extras.safety.regions, extras.safety.transient_factor);
        min_v_max = min_v_max.min(v_max);
        if v_max.is_finite() {
            speed_ratio = speed_ratio.max(speed / v_max);
        }
        let here = chain.limit_margin(q);
        if here.0 < margin.0 {
            margin = here;
        }
        if violation.is_none() {
            if let Some(i) = chain.first_violation(LimitKind::Position, q) {
                let b = &chain.bodies[i];
                violation = Some(RunStatus::JointLimit {
                    phase: task.phase_name(w.segment).to_string(),
                    waypoint: k,
                    joint: b.joint_name.clone(),
                    value: q[i],
                    lower: b.limit.lower,
                    upper: b.limit.upper,
                });
            }
        }
        for (p, (t, b)) in peak.iter_mut().zip(ld.tau.iter().zip(&chain.bodies)) {
            *p = p.max(t.abs() / b.limit.effort);
        }
        columns.tau.extend_from_slice(ld.tau.as_slice());
        columns.base_from_grasp.push(m.pose);
        columns.segment.push(w.segment);
        s.push(w.s);
        tov.push(m.tov_a2);
        tme.push(m.effort);
        tem.push(m.effective_mass);
        if detail == Detail::Waypoints {
            records.push(WaypointRecord {
                t: w.t,
                s: w.s,
                phase: task.phase_name(w.segment).to_string(),
                q: q.to_vec(),
                v: v.to_vec(),
                a: a.to_vec(),
                tau: ld.tau.as_slice().to_vec(),
                base_from_grasp: m.pose,
                base_from_object: w.base_from_object,
                direction: w.direction,
                tov_a2: m.tov_a2,
                effort: m.effort,
                effective_mass: m.effective_mass,
                grip_force_required: grip_force,
                speed,
                v_max,
            });
        }
    }
    let l2 = |f: &[f64]| trapezoid(&s, &f.iter().map(|x| x * x).collect::<Vec<_>>()).sqrt();
    let metrics = RunMetrics {
        h_tov: trapezoid(&s, &tov),
        h_tme: trapezoid(&s, &tme),
        h_tem: trapezoid(&s, &tem),
        l2_tov: l2(&tov),
        l2_tme: l2(&tme),
        l2_tem: l2(&tem),
        min_limit_margin: margin.0,
        min_limit_margin_joint: chain.bodies[margin.1].joint_name.clone(),
        peak_torque_fraction: peak,
        grip_force_max: grip.map(|_| grip_max),
        grip_margin: grip.map(|g| g.available / grip_max.max(1e-300)),
        safe_time: task.duration() * speed_ratio,
        min_v_max,
    };
    columns.trajectory = traj;
    Some(Along { metrics, columns, records, violation })
}
