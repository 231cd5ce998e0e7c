//! The feasibility filter of a grasp candidate, with the first reason it fails:
//! in order, the gripper's opening, the pads touching the object, the gripper penetrating the object at the
//! grasp, IK along the whole path (pre-grasp, descent, task) and joint position
//! limits (from the pipeline), joint velocity and torque limits from the URDF
//! along the time-parametrised descent and task, and the gripper penetrating
//! the table (box contact queries, `crate::engine::contact`) at the grasp, along
//! the descent (fingers open) and along the task (closed on the object).

use nalgebra::Vector3;
use serde::Serialize;

use crate::dynamics::rnea;
use crate::engine::contact::{penetration, BoxShape};
use crate::kinematics::frame_placement;
use crate::model::{Body, Data, LimitKind};
use crate::pipeline::run::{evaluate_run_with, Detail, RunMetrics, RunResult};
use crate::pipeline::setup::Setup;
use crate::pipeline::status::RunStatus;
use crate::planning::gripper::GripperPart;
use crate::planning::{Grasp, Task};
use crate::spatial::Pose;

/// Penetration deeper than this (m) is a collision; contact at the surface is not.
pub const PENETRATION_TOLERANCE: f64 = 1e-4;

/// Why a candidate is infeasible.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Rejection {
    /// The object's extent between the pads is outside the gripper's opening range
    /// (`width` None: the closing line through the grasp point misses the object).
    GripperWidth {
        /// The object's extent between the pads (m).
        width: Option<f64>,
        /// Narrowest opening (m).
        min: f64,
        /// Widest opening (m).
        max: f64,
    },
    /// The pads would not touch the object: it lies between them along the
    /// closing line but beyond their footprint (past the finger tips, or
    /// beside the fingers), so nothing holds it.
    NoContact,
    /// A gripper part penetrates the object at the grasp.
    InObject {
        /// Palm or finger.
        part: String,
        /// How deep (m).
        depth: f64,
    },
    /// IK failed or a joint left its position limits (the pipeline's status).
    Path {
        /// The pipeline's status.
        status: RunStatus,
    },
    /// A joint velocity beyond its URDF limit.
    VelocityLimit {
        /// `descend` or a task segment.
        phase: String,
        /// Where in that phase.
        waypoint: usize,
        /// The joint.
        joint: String,
        /// Its value (rad/s).
        value: f64,
        /// Its URDF limit.
        limit: f64,
    },
    /// A joint torque beyond its URDF effort limit.
    TorqueLimit {
        /// `descend` or a task segment.
        phase: String,
        /// Where in that phase.
        waypoint: usize,
        /// The joint.
        joint: String,
        /// Its value (N·m).
        value: f64,
        /// Its URDF limit.
        limit: f64,
    },
    /// A gripper part penetrates the table.
    Table {
        /// `grasp`, `descend` or a task segment.
        phase: String,
        /// Where in that phase.
        waypoint: usize,
        /// Palm or finger.
        part: String,
        /// How deep (m).
        depth: f64,
    },
}

impl Rejection {
    #[must_use]
    /// The reason's name in reports.
    pub fn label(&self) -> &'static str {
        match self {
            Rejection::GripperWidth { .. } => "gripper_width",
            Rejection::NoContact => "no_contact",
            Rejection::InObject { .. } => "in_object",
            Rejection::Path { status } => status.label(),
            Rejection::VelocityLimit { .. } => "velocity_limit",
            Rejection::TorqueLimit { .. } => "torque_limit",
            Rejection::Table { .. } => "table_collision",
        }
    }

    #[must_use]
    /// One line: where and why.
    pub fn describe(&self) -> String {
        match self {
            Rejection::GripperWidth { width: Some(w), min, max } => {
                format!("gripper_width: the object is {w:.4} m between the pads, the gripper opens {min}..{max} m")
            }
            Rejection::GripperWidth { width: None, .. } => {
                "gripper_width: the closing line through the grasp point misses the object".into()
            }
            Rejection::NoContact => {
                "no_contact: the pads would not touch the object (it lies beyond their footprint)".into()
            }
            Rejection::InObject { part, depth } => {
                format!("in_object: the {part} is {depth:.4} m inside the object at the grasp")
            }
            Rejection::Path { status } => status.describe(),
            Rejection::VelocityLimit { phase, waypoint, joint, value, limit } => {
                format!(
                    "velocity_limit in {phase} at waypoint {waypoint}: |{joint}| = {:.4} rad/s > {limit}",
                    value.abs()
                )
            }
            Rejection::TorqueLimit { phase, waypoint, joint, value, limit } => {
                format!("torque_limit in {phase} at waypoint {waypoint}: |{joint}| = {:.3} N·m > {limit}", value.abs())
            }
            Rejection::Table { phase, waypoint, part, depth } => {
                format!(
                    "table_collision in {phase} at waypoint {waypoint}: the {part} is {depth:.4} m inside the table"
                )
            }
        }
    }
}

/// The table as a box and the gripper's parts wide open, for the table
/// checks; and the object's ray and contact queries when it is not a box.
pub struct TableClearance {
    table: (BoxShape, Pose),
    open: [GripperPart; 3],
    object: Option<std::sync::Arc<crate::engine::solid::SolidQuery>>,
}

fn shape(part: &GripperPart) -> BoxShape {
    BoxShape { half_extents: part.half_extents }
}

impl TableClearance {
    /// The scene's table and gripper, and the object's queries when it is not a box.
    #[must_use]
    pub fn new(setup: &Setup) -> TableClearance {
        let o = &setup.scene.object;
        let object = (!o.is_box()).then(|| std::sync::Arc::new(crate::engine::solid::SolidQuery::new(&o.solid)));
        TableClearance::with_object(setup, object)
    }

    /// `setup`'s table and gripper with this clearance's object queries: for a
    /// variant of the scene whose object has the same shape (a mesh's convex
    /// decomposition is made once, not per variant).
    #[must_use]
    pub fn sharing_object(&self, setup: &Setup) -> TableClearance {
        TableClearance::with_object(setup, self.object.clone())
    }

    fn with_object(setup: &Setup, object: Option<std::sync::Arc<crate::engine::solid::SolidQuery>>) -> TableClearance {
        let t = &setup.scene.table;
        let tpose = Pose::from_parts(nalgebra::Translation3::from(t.position), nalgebra::Rotation3::identity());
        TableClearance {
            table: (BoxShape { half_extents: t.size / 2.0 }, tpose),
            open: setup.scene.gripper.parts(setup.scene.gripper.max_opening),
            object,
        }
    }

    /// The deepest penetration of any part into the table with the tool at `base_from_tool`.
    fn table_hit(&self, parts: &[GripperPart; 3], base_from_tool: &Pose) -> Option<(String, f64)> {
        let (table, tp) = &self.table;
        let mut worst: Option<(String, f64)> = None;
        for p in parts {
            let pose = base_from_tool * p.tool_from_part;
            let part = shape(p);
            // Cheap separation test on the axis-aligned bounds first.
            let d =
                (pose.translation.vector - tp.translation.vector).abs() - part.aabb_half(&pose) - table.half_extents;
            if d.max() > 0.0 {
                continue;
            }
            if let Some(depth) = penetration(&part, &pose, table, tp) {
                if depth > PENETRATION_TOLERANCE && worst.as_ref().is_none_or(|w| depth > w.1) {
                    worst = Some((p.name.to_string(), depth));
                }
            }
        }
        worst
    }
}

/// The object's width between the pads of `grasp`: the chord of the line
/// along the tool's closing axis (y) through the grasp point, by ray casts on
/// `solid`; `None` when the point is not inside it.
#[must_use]
pub fn closing_width_of(
    query: &crate::engine::solid::SolidQuery,
    grasp: &Grasp,
    solid: &crate::model::Solid,
) -> Option<f64> {
    let p = grasp.object_from_grasp.translation.vector;
    let y = grasp.object_from_grasp.rotation * Vector3::y();
    let reach = solid.bounding_box().0.norm() + p.norm() + 1.0;
    query.width_through(&p, &y, reach).map(|c| c.leave - c.enter)
}

/// The checks that need no path: the opening range, the gripper inside the
/// object, and the gripper inside the table at the grasp (the object standing where the scene puts it).
#[must_use]
pub fn check_grasp_geometry(setup: &Setup, geometry: &TableClearance, grasp: &Grasp) -> Option<Rejection> {
    let g = &setup.scene.gripper;
    let size = setup.scene.object.size;
    let width = match &geometry.object {
        None => grasp.closing_width(&size),
        Some(q) => closing_width_of(q, grasp, &setup.scene.object.solid),
    };
    let w = match width {
        Some(w) if w >= g.min_opening && w <= g.max_opening => w,
        _ => return Some(Rejection::GripperWidth { width, min: g.min_opening, max: g.max_opening }),
    };
    if setup.pad_patch(grasp).is_none() {
        return Some(Rejection::NoContact);
    }
    let closed = g.parts(w);
    let obj = BoxShape { half_extents: size / 2.0 };
    for p in &closed {
        let pose = grasp.object_from_grasp * p.tool_from_part;
        let depth = match &geometry.object {
            None => penetration(&shape(p), &pose, &obj, &Pose::identity()),
            Some(q) => q.penetration(&p.half_extents, &pose),
        };
        if let Some(depth) = depth {
            if depth > PENETRATION_TOLERANCE {
                return Some(Rejection::InObject { part: p.name.to_string(), depth });
            }
        }
    }
    let base_from_tool = setup.scene.object.base_from_object * grasp.object_from_grasp;
    if let Some((part, depth)) = geometry.table_hit(&closed, &base_from_tool) {
        return Some(Rejection::Table { phase: "grasp".into(), waypoint: 0, part, depth });
    }
    None
}

/// The checks along an evaluated run: its status, velocity and torque limits,
/// and the table. `result` must come from `evaluate_run_with(setup, task, grasp, _)`.
#[must_use]
pub fn check_run(
    setup: &Setup,
    geometry: &TableClearance,
    task: &Task,
    grasp: &Grasp,
    result: &RunResult,
) -> Option<Rejection> {
    let tp = match (&result.status, &result.task_path) {
        (RunStatus::Ok, Some(tp)) => tp,
        (status, _) => return Some(Rejection::Path { status: status.clone() }),
    };
    let chain = &setup.chain;
    let phase = |k: usize| task.phase_name(tp.segment[k]).to_string();
    let descent = result.descent.as_ref();
    // Velocities and torques, then the table; each along the descent (empty gripper), then the task.
    if let Some(r) = limit_excess(setup, task, result) {
        return Some(r);
    }
    if let Some(d) = descent {
        let mut data = Data::new(chain);
        for k in 0..d.len() {
            let x = frame_placement(chain, &mut data, d.q(k), setup.frame);
            if let Some((part, depth)) = geometry.table_hit(&geometry.open, &x) {
                return Some(Rejection::Table { phase: "descend".into(), waypoint: k, part, depth });
            }
        }
    }
    let width = match &geometry.object {
        None => grasp.closing_width(&setup.scene.object.size),
        Some(q) => closing_width_of(q, grasp, &setup.scene.object.solid),
    };
    let width = width.unwrap_or(setup.scene.gripper.min_opening);
    let closed = setup.scene.gripper.parts(width);
    for (k, x) in tp.base_from_grasp.iter().enumerate() {
        if let Some((part, depth)) = geometry.table_hit(&closed, x) {
            return Some(Rejection::Table { phase: phase(k), waypoint: k, part, depth });
        }
    }
    None
}

/// What `evaluate` and `sweep` mark beside a run's status (the status stays
/// the pipeline's): with a `[gripper]` (`clearance` given), `pareto`'s first
/// reason to reject the candidate, its geometry and then, for an `ok` run, the
/// checks along its path; without one, [`limit_excess`]. `result` must come
/// from `evaluate_run_with(setup, task, grasp, Detail::Full)`.
#[must_use]
pub fn run_mark(
    setup: &Setup,
    clearance: Option<&TableClearance>,
    task: &Task,
    grasp: &Grasp,
    result: &RunResult,
) -> Option<Rejection> {
    let along_path = |c| match result.status {
        RunStatus::Ok => check_run(setup, c, task, grasp, result),
        _ => limit_excess(setup, task, result),
    };
    match clearance {
        Some(c) => check_grasp_geometry(setup, c, grasp).or_else(|| along_path(c)),
        None => limit_excess(setup, task, result),
    }
}

/// The first joint velocity beyond its URDF limit along the descent, then
/// the task; else [`torque_excess`]: `pareto`'s `velocity_limit` and
/// `torque_limit` rejections, and the mark beside `evaluate`'s status (which
/// keeps the run `ok`). `None` also for a run without a task path.
#[must_use]
pub fn limit_excess(setup: &Setup, task: &Task, result: &RunResult) -> Option<Rejection> {
    let tp = result.task_path.as_ref()?;
    let chain = &setup.chain;
    let bodies = &chain.bodies;
    let velocity = |v: &[f64]| chain.first_violation(LimitKind::Velocity, v);
    if let Some(d) = result.descent.as_ref() {
        for k in 0..d.len() {
            if let Some(i) = velocity(d.v(k)) {
                return Some(vel(bodies, "descend", k, i, d.v(k)[i]));
            }
        }
    }
    for k in 0..tp.trajectory.len() {
        let v = tp.trajectory.v(k);
        if let Some(i) = velocity(v) {
            return Some(vel(bodies, task.phase_name(tp.segment[k]), k, i, v[i]));
        }
    }
    torque_excess(setup, task, result)
}

/// The first waypoint where the analytic torque of a joint exceeds its URDF
/// effort limit, along the descent (empty gripper, RNEA), then the task (the
/// run's torques with the object): `pareto`'s `torque_limit` rejection, and
/// the mark beside `evaluate`'s status (which keeps the run `ok`). `None` also
/// for a run without a task path.
#[must_use]
pub fn torque_excess(setup: &Setup, task: &Task, result: &RunResult) -> Option<Rejection> {
    let chain = &setup.chain;
    let bodies = &chain.bodies;
    let tp = result.task_path.as_ref()?;
    if let Some(d) = &result.descent {
        let mut data = Data::new(chain);
        for k in 0..d.len() {
            let tau = rnea(chain, &mut data, d.q(k), d.v(k), d.a(k));
            if let Some(i) = chain.first_violation(LimitKind::Effort, tau.as_slice()) {
                return Some(torque(bodies, "descend", k, i, tau[i]));
            }
        }
    }
    (0..tp.trajectory.len()).find_map(|k| {
        let tau = tp.tau(k);
        chain
            .first_violation(LimitKind::Effort, tau)
            .map(|i| torque(bodies, task.phase_name(tp.segment[k]), k, i, tau[i]))
    })
}

fn vel(bodies: &[Body], phase: &str, k: usize, i: usize, value: f64) -> Rejection {
    Rejection::VelocityLimit {
        phase: phase.into(),
        waypoint: k,
        joint: bodies[i].joint_name.clone(),
        value,
        limit: bodies[i].limit.velocity,
    }
}

fn torque(bodies: &[Body], phase: &str, k: usize, i: usize, value: f64) -> Rejection {
    Rejection::TorqueLimit {
        phase: phase.into(),
        waypoint: k,
        joint: bodies[i].joint_name.clone(),
        value,
        limit: bodies[i].limit.effort,
    }
}

/// One candidate evaluated on one task: the pipeline's metrics when its path
/// could be computed, and the first reason it is infeasible, if any.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct CandidateOutcome {
    /// The pipeline's metrics, when its path could be computed.
    pub metrics: Option<RunMetrics>,
    /// The first failed check, if any.
    pub rejection: Option<Rejection>,
}

/// TableClearance checks, then the pipeline, then the checks along its path. Metrics
/// are kept for runs rejected by velocity, torque or table, so they can be compared.
/// [`crate::error::Error::Interrupted`] once Ctrl-C or SIGTERM asked to stop.
pub fn evaluate_candidate(
    setup: &Setup,
    geometry: &TableClearance,
    task: &Task,
    grasp: &Grasp,
) -> Result<CandidateOutcome, crate::error::Error> {
    // After Ctrl-C the remaining candidates (millions, perhaps) cost an atomic
    // load each, and a parallel collect into `Result` stops at the first.
    if crate::pipeline::interrupt::requested() {
        return Err(crate::error::Error::Interrupted);
    }
    if let Some(r) = check_grasp_geometry(setup, geometry, grasp) {
        return Ok(CandidateOutcome { metrics: None, rejection: Some(r) });
    }
    let result = evaluate_run_with(setup, task, grasp, Detail::Summary)?;
    let rejection = check_run(setup, geometry, task, grasp, &result);
    Ok(CandidateOutcome { metrics: result.metrics, rejection })
}
