//! Grasp candidates of one task compared as a multi-objective problem over the
//! chosen objectives (default the paper's three), each minimised as a cost
//! normalised by its maximum over the feasible candidates: `1 − H_TOV/max`,
//! `H_TME/max`, `H_TEM/max`, `grip load/max` (grip load = the largest squeeze
//! force the grasp needs over the one available). Every candidate goes through
//! the feasibility filter in parallel, then the front analysis
//! ([`crate::metrics::pareto::analyse`]) of the feasible ones. The result is a
//! flat report ([`ParetoReport`]) the exporters write as JSON, CSV and text.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::Error;
use crate::kinematics::ik::Integrator;
use crate::metrics::objective::{largest, Norm, Objective, Values};
use crate::metrics::pareto::{analyse, FrontAnalysis, Point};
use crate::model::quaternion_w_positive;
use crate::pipeline::feasibility::{evaluate_candidate, CandidateOutcome, Rejection, TableClearance};
use crate::pipeline::setup::Setup;
use crate::planning::{Grasp, Task};

/// One candidate in the report.
#[derive(Clone, Debug, Serialize)]
pub struct CandidateRow {
    /// Candidate number.
    pub grasp: usize,
    /// Its label (`paper 3`, `top close-x+ y=-0.220`, a file's id).
    pub label: String,
    /// Tool position in the object frame (m).
    pub position_in_object: [f64; 3],
    /// Tool orientation in the object frame, `[qx, qy, qz, qw]`.
    pub quaternion_in_object: [f64; 4],
    /// Tool z (approach) axis in the object frame.
    pub approach_in_object: [f64; 3],
    /// Tool y (closing) axis in the object frame.
    pub closing_axis_in_object: [f64; 3],
    /// The object's extent between the finger pads (m).
    pub closing_width: Option<f64>,
    /// Passed every check of the feasibility filter.
    pub feasible: bool,
    /// `ok`, or the label of the first failed check.
    pub status: String,
    /// The first failed check in words.
    pub reason: Option<String>,
    /// `∫ a² ds`.
    pub h_tov: Option<f64>,
    /// `∫ τᵀτ ds` (N²·m²).
    pub h_tme: Option<f64>,
    /// `∫ m_e ds` (kg).
    pub h_tem: Option<f64>,
    /// The squeeze force available over the largest the grasp needs (scenes with a grip model).
    pub grip_margin: Option<f64>,
    /// Minimised costs, one per objective of the report (feasible candidates).
    pub cost: Option<Vec<f64>>,
    /// Pareto rank among the feasible candidates (0 = front).
    pub rank: Option<usize>,
    /// `max_w min_q w·(q − p)` over the front (≥ 0: some weighted sum selects it).
    pub support_margin: Option<f64>,
    /// Whether some weighted sum with non-negative weights selects it.
    pub weighted_sum_selectable: Option<bool>,
}

/// The comparison of one task's candidates.
#[derive(Clone, Debug, Serialize)]
pub struct ParetoReport {
    /// Task name.
    pub task: String,
    /// `scene`, `dense`, or the candidate file.
    pub grasp_set: String,
    /// The IK integrator used.
    pub integrator: Integrator,
    /// Gravity on or off.
    pub gravity: bool,
    /// The objectives compared, in the order of every cost vector.
    pub objectives: Vec<Objective>,
    /// Weights of the weighted-sum choice, one per objective.
    pub weights: Vec<f64>,
    /// Candidates evaluated.
    pub candidate_count: usize,
    /// Candidates that passed every check.
    pub feasible_count: usize,
    /// Rejections per reason.
    pub rejected_by: BTreeMap<String, usize>,
    /// Front candidates' numbers.
    pub front: Vec<usize>,
    /// The candidate minimising the weighted sum.
    pub weighted_sum_choice: Option<usize>,
    /// The front's knee.
    pub knee: Option<usize>,
    /// Front candidates no weighted sum selects.
    pub unselectable_by_any_weighted_sum: Vec<usize>,
    /// Best cost per objective on the front.
    pub ideal: Option<Vec<f64>>,
    /// Worst cost per objective on the front.
    pub nadir: Option<Vec<f64>>,
    /// Every candidate.
    pub candidates: Vec<CandidateRow>,
}

/// What needs the scene's `[gripper]` in the feasibility filter, for the error without one.
pub const FILTER_NEEDS: &str =
    "the feasibility filter (the opening range, the fingers and palm against the object and the table)";

/// Every candidate through the feasibility filter, in parallel, results in input
/// order. `progress` is called once per finished candidate.
pub fn evaluate_candidates(
    setup: &Setup,
    task: &Task,
    grasps: &[Grasp],
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<CandidateOutcome>, Error> {
    setup.scene.require_gripper(FILTER_NEEDS)?;
    let geometry = TableClearance::new(setup);
    grasps
        .par_iter()
        .map(|g| {
            let r = evaluate_candidate(setup, &geometry, task, g);
            progress();
            r
        })
        .collect()
}

/// The normalised costs of the feasible candidates that have every objective:
/// `(indices, points)`, each point in the order of `objectives`.
#[must_use]
pub fn feasible_costs(outcomes: &[CandidateOutcome], objectives: &[Objective]) -> (Vec<usize>, Vec<Point>) {
    let values = |o: &CandidateOutcome| -> Option<Values> {
        let v = o.metrics.as_ref().filter(|_| o.rejection.is_none())?.values(Norm::Integral);
        objectives.iter().all(|&k| v.has(k)).then_some(v)
    };
    let ok: Vec<(usize, Values)> = outcomes.iter().enumerate().filter_map(|(i, o)| Some((i, values(o)?))).collect();
    let max: Vec<f64> = objectives.iter().map(|&k| largest(ok.iter().map(|(_, v)| v[k]))).collect();
    let points =
        ok.iter().map(|(_, v)| objectives.iter().zip(&max).map(|(&k, &m)| k.cost(v[k], m)).collect()).collect();
    (ok.into_iter().map(|(i, _)| i).collect(), points)
}

/// What a report is about besides its candidates.
#[derive(Clone, Debug)]
pub struct ReportContext {
    /// `scene`, `dense`, or the candidate file.
    pub grasp_set: String,
    /// The objectives compared.
    pub objectives: Vec<Objective>,
    /// Weights of the weighted-sum choice, one per objective.
    pub weights: Vec<f64>,
}

/// The flat report of a comparison.
#[must_use]
pub fn pareto_report(
    setup: &Setup,
    task: &Task,
    grasps: &[Grasp],
    outcomes: &[CandidateOutcome],
    context: ReportContext,
) -> ParetoReport {
    let (ok, points) = feasible_costs(outcomes, &context.objectives);
    let FrontAnalysis { ranks, front, margins, selectable, choice, knee, ideal_nadir } =
        analyse(&points, &context.weights);
    let number = |k: usize| grasps[ok[k]].number;
    let mut slot: Vec<Option<usize>> = vec![None; grasps.len()];
    for (k, &i) in ok.iter().enumerate() {
        slot[i] = Some(k);
    }
    let object = &setup.scene.object;
    let rays = (!object.is_box()).then(|| crate::engine::solid::SolidQuery::rays_only(&object.solid));
    let width = |g: &Grasp| match &rays {
        None => g.closing_width(&object.size),
        Some(q) => crate::pipeline::feasibility::closing_width_of(q, g, &object.solid),
    };
    let mut rejected_by = BTreeMap::new();
    let mut candidates = Vec::with_capacity(grasps.len());
    for (i, (g, o)) in grasps.iter().zip(outcomes).enumerate() {
        let q = quaternion_w_positive(&g.object_from_grasp);
        let k = slot[i];
        let r = g.object_from_grasp.rotation.matrix();
        if let Some(rej) = &o.rejection {
            *rejected_by.entry(rej.label().to_string()).or_insert(0) += 1;
        }
        candidates.push(CandidateRow {
            grasp: g.number,
            label: g.label.clone(),
            position_in_object: g.object_from_grasp.translation.vector.into(),
            quaternion_in_object: [q.i, q.j, q.k, q.w],
            approach_in_object: r.column(2).into_owned().into(),
            closing_axis_in_object: r.column(1).into_owned().into(),
            closing_width: width(g),
            feasible: k.is_some(),
            status: o.rejection.as_ref().map_or("ok", Rejection::label).to_string(),
            reason: o.rejection.as_ref().map(Rejection::describe),
            h_tov: o.metrics.as_ref().map(|m| m.h_tov),
            h_tme: o.metrics.as_ref().map(|m| m.h_tme),
            h_tem: o.metrics.as_ref().map(|m| m.h_tem),
            grip_margin: o.metrics.as_ref().and_then(|m| m.grip_margin),
            cost: k.map(|k| points[k].clone()),
            rank: k.map(|k| ranks[k]),
            support_margin: k.and_then(|k| margins[k]),
            weighted_sum_selectable: k.and_then(|k| selectable[k]),
        });
    }
    ParetoReport {
        task: task.name.clone(),
        grasp_set: context.grasp_set,
        integrator: setup.scene.ik.integrator,
        gravity: setup.gravity(),
        objectives: context.objectives,
        weights: context.weights,
        candidate_count: grasps.len(),
        feasible_count: ok.len(),
        rejected_by,
        front: front.iter().map(|&k| number(k)).collect(),
        weighted_sum_choice: choice.map(number),
        knee: knee.map(number),
        unselectable_by_any_weighted_sum: (0..points.len())
            .filter(|&k| selectable[k] == Some(false))
            .map(number)
            .collect(),
        ideal: ideal_nadir.as_ref().map(|(a, _)| a.clone()),
        nadir: ideal_nadir.map(|(_, b)| b),
        candidates,
    }
}
