//! JSON exporters: the flat `Serialize` views of results that the JSON files
//! hold (the per-run summary of an evaluation; simulation summaries and Pareto
//! reports serialise as they are).

use serde::Serialize;

use crate::metrics::objective::Norm;
use crate::metrics::objective::Objective::{Tem, Tme, Tov};
use crate::model::quaternion_w_positive;
use crate::pipeline::{Inputs, RunMetrics, RunStatus, TaskOutcome};

/// Pretty JSON of `value` with a trailing newline.
pub fn to_pretty<T: Serialize + ?Sized>(value: &T) -> serde_json::Result<String> {
    Ok(serde_json::to_string_pretty(value)? + "\n")
}

#[derive(Serialize)]
struct RunSummary<'a> {
    task: &'a str,
    grasp: usize,
    label: &'a str,
    #[serde(flatten)]
    status: &'a RunStatus,
    metrics: Option<&'a RunMetrics>,
    normalised: Option<NormalisedSummary>,
    peak_torque_fraction_by_joint: Vec<(String, f64)>,
}

#[derive(Serialize)]
struct NormalisedSummary {
    tov: f64,
    tme: f64,
    tem: f64,
}

#[derive(Serialize)]
struct TaskSummary<'a> {
    task: &'a str,
    description: &'a str,
    duration: f64,
    sample_rate: f64,
    segments: Vec<SegmentSummary<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    path: Option<PathSummary<'a>>,
    /// The task file exactly as read.
    task_toml: &'a str,
    best_tov: Option<usize>,
    best_tme: Option<usize>,
    best_tem: Option<usize>,
    conflict: bool,
    verdict: &'a str,
}

#[derive(Serialize)]
struct SegmentSummary<'a> {
    name: &'a str,
    translation: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    rotation: Option<TurnSummary>,
    duration: f64,
    /// `None` for a path file's phase.
    #[serde(skip_serializing_if = "Option::is_none")]
    time_law: Option<crate::planning::TimeLaw>,
    #[serde(skip_serializing_if = "Option::is_none")]
    accel_fraction: Option<f64>,
}

#[derive(Serialize)]
struct TurnSummary {
    axis: [f64; 3],
    angle_deg: f64,
    pivot: [f64; 3],
}

#[derive(Serialize)]
struct PathSummary<'a> {
    file: &'a str,
    rows: usize,
    relative: bool,
}

/// The segments of a task, or the phases of a path task (their start-to-end displacement).
fn segment_summaries(task: &crate::planning::Task) -> Vec<SegmentSummary<'_>> {
    if let Some(p) = &task.path {
        let start = crate::spatial::Pose::identity();
        return task
            .phases()
            .into_iter()
            .zip(&p.phase_names)
            .map(|(ph, name)| {
                let a = task.state(ph.start, &start).pose.translation.vector;
                let b = task.state(ph.start + ph.duration, &start).pose.translation.vector;
                SegmentSummary {
                    name,
                    translation: (b - a).into(),
                    rotation: None,
                    duration: ph.duration,
                    time_law: None,
                    accel_fraction: None,
                }
            })
            .collect();
    }
    task.segments
        .iter()
        .map(|g| SegmentSummary {
            name: &g.name,
            translation: g.translation.into(),
            rotation: g.rotation.as_ref().map(|r| TurnSummary {
                axis: r.axis.into_inner().into(),
                angle_deg: r.angle.to_degrees(),
                pivot: r.pivot.into(),
            }),
            duration: g.duration,
            time_law: Some(g.time_law),
            accel_fraction: (g.time_law == crate::planning::TimeLaw::Trapezoidal).then_some(g.accel_fraction),
        })
        .collect()
}

#[derive(Serialize)]
struct GraspSummary {
    number: usize,
    label: String,
    position_in_object: [f64; 3],
    quaternion_in_object: [f64; 4],
}

#[derive(Serialize)]
/// The contents of `report/summary.json`.
pub struct RunSummaryFile<'a> {
    postgrasp_version: &'a str,
    /// True when Ctrl-C stopped the sweep: runs with status `interrupted` did not run.
    interrupted: bool,
    scene: &'a str,
    scene_description: &'a str,
    gravity: bool,
    comparison: Norm,
    object_mass: f64,
    object_size: [f64; 3],
    object_position: [f64; 3],
    start: Vec<(String, f64)>,
    grasps: Vec<GraspSummary>,
    /// The scene file exactly as read (every parameter used, IK and controller settings included).
    scene_toml: &'a str,
    tasks: Vec<TaskSummary<'a>>,
    runs: Vec<RunSummary<'a>>,
    status_counts: std::collections::BTreeMap<&'static str, usize>,
}

/// The JSON view of an evaluation (`report/summary.json`).
#[must_use]
pub fn run_summary<'a>(
    inputs: &'a Inputs,
    outcomes: &'a [TaskOutcome],
    norm: Norm,
    interrupted: bool,
) -> RunSummaryFile<'a> {
    let s = &inputs.setup.scene;
    let joints = inputs.setup.chain.joint_names();
    let mut counts = std::collections::BTreeMap::new();
    let mut runs = Vec::new();
    for o in outcomes {
        for (r, n) in o.runs.iter().zip(&o.selection.normalised) {
            *counts.entry(r.status.label()).or_insert(0) += 1;
            runs.push(RunSummary {
                task: &o.task.name,
                grasp: r.grasp,
                label: &r.label,
                status: &r.status,
                metrics: r.metrics.as_ref(),
                normalised: n.map(|n| NormalisedSummary { tov: n[Tov], tme: n[Tme], tem: n[Tem] }),
                peak_torque_fraction_by_joint: r
                    .metrics
                    .as_ref()
                    .map(|m| joints.iter().map(|j| j.to_string()).zip(m.peak_torque_fraction.iter().copied()).collect())
                    .unwrap_or_default(),
            });
        }
    }
    RunSummaryFile {
        postgrasp_version: env!("CARGO_PKG_VERSION"),
        interrupted,
        scene: &s.source,
        scene_description: &s.description,
        gravity: inputs.setup.gravity(),
        comparison: norm,
        object_mass: s.object.mass,
        object_size: s.object.size.into(),
        object_position: s.object.base_from_object.translation.vector.into(),
        start: inputs
            .setup
            .chain
            .joint_names()
            .iter()
            .map(|j| j.to_string())
            .zip(inputs.setup.q_start.iter().copied())
            .collect(),
        grasps: inputs
            .grasps
            .iter()
            .map(|g| {
                let q = quaternion_w_positive(&g.object_from_grasp);
                GraspSummary {
                    number: g.number,
                    label: g.label.clone(),
                    position_in_object: g.object_from_grasp.translation.vector.into(),
                    quaternion_in_object: [q.i, q.j, q.k, q.w],
                }
            })
            .collect(),
        scene_toml: &s.source_text,
        tasks: outcomes
            .iter()
            .map(|o| TaskSummary {
                task: &o.task.name,
                description: &o.task.description,
                duration: o.task.duration(),
                sample_rate: o.task.sample_rate,
                task_toml: &o.task.source_text,
                segments: segment_summaries(o.task),
                path: o.task.path.as_ref().map(|p| PathSummary {
                    file: &p.file,
                    rows: p.times.len(),
                    relative: p.relative,
                }),
                best_tov: o.selection.best_tov,
                best_tme: o.selection.best_tme,
                best_tem: o.selection.best_tem,
                conflict: o.selection.conflict,
                verdict: &o.selection.verdict,
            })
            .collect(),
        runs,
        status_counts: counts,
    }
}
