//! `postgrasp pareto`: the grasp candidates of one task compared as a
//! three-objective problem ([`crate::pipeline::comparison`]): the scene's
//! grasps, the dense set of its `[grasp_space]`, or a candidate file, each
//! through the feasibility filter. Writes the report as JSON and CSV, three
//! figures, and prints it.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{check_grip_objective, drawn, pretty, write_figure, Console, Prepared, RunSet, Shard, Study};
use crate::error::{BadInput, StudyResult};
use crate::export::{csv, markdown, plots};
use crate::kinematics::ik::Integrator;
use crate::metrics::objective::{check_weights, Objective};
use crate::output::{write_atomic, write_bytes};
use crate::pipeline::comparison::{evaluate_candidates, pareto_report, ParetoReport, ReportContext};
use crate::pipeline::feasibility::CandidateOutcome;
use crate::planning::Grasp;

/// Everything that decides `pareto`'s outputs (what every shard of a split shares).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParetoRequest {
    /// The scene, the one task and the candidates (no grasp model: the filter needs none).
    pub runs: RunSet,
    /// The objectives compared (two or more).
    pub objectives: Vec<Objective>,
    /// Weights of the weighted-sum choice, one per objective (`None`: all 1).
    pub weights: Option<Vec<f64>>,
    /// Override of the scene's IK integrator.
    pub integrator: Option<Integrator>,
}

/// `pareto` ready to run: the candidates of one task, compared.
pub struct Comparison {
    base: Prepared<ParetoRequest>,
    weights: Vec<f64>,
}

/// What an interrupted `pareto` says.
const STOPPED: &str = "interrupted: no Pareto report written";

impl Study for Comparison {
    const NAME: &'static str = "pareto";
    const WRITES_PER_UNIT: bool = false;
    const UNITS: &'static str = "candidates";
    type Request = ParetoRequest;
    type Result = CandidateOutcome;
    type Output = ParetoReport;

    fn prepare(request: &ParetoRequest) -> StudyResult<Comparison> {
        let weights = check_weights(&request.objectives, request.weights.as_deref()).map_err(BadInput)?;
        let mut base = Prepared::load(request, &request.runs, Vec::new())?;
        let inputs = &mut base.inputs;
        if let Some(i) = request.integrator {
            inputs.setup.scene.ik.integrator = i;
        }
        inputs.setup.scene.require_gripper(crate::pipeline::comparison::FILTER_NEEDS)?;
        check_grip_objective(&request.objectives, inputs)?;
        Ok(Comparison { base, weights })
    }
    fn prepared(&self) -> &Prepared<ParetoRequest> {
        &self.base
    }
    fn unit_count(&self) -> usize {
        self.base.inputs.grasps.len()
    }
    fn folders(&self) -> Vec<&'static str> {
        vec!["report"]
    }
    fn progress(&self, selected: usize) -> (u64, &'static str) {
        (selected as u64, "evaluating")
    }
    fn stopped(&self, _: Option<Shard>) -> String {
        STOPPED.into()
    }
    fn evaluate(
        &self,
        selected: &[usize],
        _: &Path,
        progress: &(dyn Fn() + Sync),
    ) -> StudyResult<Vec<CandidateOutcome>> {
        let all = &self.base.inputs.grasps;
        // A shard's own candidates; the whole set as it is (no copy of millions).
        let shard_grasps: Vec<Grasp>;
        let mine: &[Grasp] = if selected.len() == all.len() {
            all
        } else {
            shard_grasps = selected.iter().map(|&i| all[i].clone()).collect();
            &shard_grasps
        };
        Ok(evaluate_candidates(&self.base.inputs.setup, &self.base.inputs.tasks[0], mine, progress)?)
    }
    /// The report, its files and the printout from every candidate's outcome.
    fn finish(&self, outcomes: Vec<CandidateOutcome>, out: &Path, console: &Console) -> StudyResult<ParetoReport> {
        let (setup, task) = (&self.base.inputs.setup, &self.base.inputs.tasks[0]);
        let context = ReportContext {
            grasp_set: self.base.inputs.grasp_set.clone(),
            objectives: self.base.request.objectives.clone(),
            weights: self.weights.clone(),
        };
        let report = pareto_report(setup, task, &self.base.inputs.grasps, &outcomes, context);
        let dir = out.join("report");
        let stem = format!("pareto_{}", task.name);
        let json_path = dir.join(format!("{stem}.json"));
        write_bytes(&json_path, pretty(&report)?.as_bytes())?;
        write_atomic(&dir.join(format!("{stem}.csv")), |w| csv::pareto_candidates(w, &report))?;
        write_atomic(&dir.join(format!("{stem}_chosen.csv")), |w| csv::chosen_candidates(w, &report))?;
        for (kind, fig) in figures(&report, &setup.scene.object.solid) {
            let fig = drawn(&format!("the Pareto {kind} figure"), fig)?;
            write_figure(&dir, &format!("{stem}_{kind}"), &fig)?;
        }
        let title =
            format!("postgrasp pareto: {} on {} ({})", task.name, setup.scene.description, self.base.inputs.grasp_set);
        let value = serde_json::to_value(&report).map_err(|e| crate::error::Failure::Internal(e.to_string()))?;
        let page = crate::export::html::pareto_page(&value, &setup.scene.object.solid, &title);
        write_bytes(&dir.join("index.html"), page.as_bytes())?;
        console.say(&markdown::pareto_text(&report, task, &json_path));
        Ok(report)
    }
}

/// The objective-space projections, parallel coordinates and the candidates on the object.
fn figures<'a>(
    r: &'a ParetoReport,
    solid: &'a crate::model::Solid,
) -> [(&'static str, Result<plots::Figure, String>); 3] {
    let points: Vec<plots::ParetoPoint> = r
        .candidates
        .iter()
        .filter_map(|c| {
            Some(plots::ParetoPoint {
                label: c.grasp.to_string(),
                cost: c.cost.clone()?,
                rank: c.rank?,
                supported: c.weighted_sum_selectable.unwrap_or(true),
            })
        })
        .collect();
    let marks: Vec<plots::GraspMark> = r
        .candidates
        .iter()
        .map(|c| plots::GraspMark {
            point: c.position_in_object,
            approach: c.approach_in_object,
            class: match c.rank {
                Some(0) => plots::MarkClass::Front,
                Some(_) => plots::MarkClass::Feasible,
                None => plots::MarkClass::Infeasible,
            },
        })
        .collect();
    let name = &r.task;
    let names: Vec<&str> = r.objectives.iter().map(|o| o.cost_label()).collect();
    [
        (
            "projections",
            plots::pareto_projections(
                &format!("{name}: grasps in objective space (red: Pareto front; ring: no weighted sum selects it)"),
                &names,
                &points,
            ),
        ),
        (
            "parallel",
            plots::parallel_coordinates(&format!("{name}: parallel coordinates (red: Pareto front)"), &names, &points),
        ),
        (
            "grasps",
            plots::grasps_on_object(
                &format!(
                    "{name}: {} candidates on the object (red: Pareto front, blue: feasible, grey: rejected; tick: approach)",
                    r.candidate_count
                ),
                solid,
                &marks,
            ),
        ),
    ]
}
