//! `postgrasp evaluate`: the paper pipeline for every (task, grasp), with the
//! per-task comparison, waypoint CSVs, a JSON/CSV summary, report.md and figures.

use std::path::Path;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{
    drawn, finish_gates, gate_spec, pretty, write_figure, Console, GateSource, Gates, Prepared, RunSet, Shard, Study,
};
use crate::error::{Interrupted, StudyResult};
use crate::export::{csv, json, markdown, plots};
use crate::metrics::objective::Norm;
use crate::output::{write_atomic, write_bytes};
use crate::pipeline::sweep::{any_interrupted, evaluate_pairs, outcomes};
use crate::pipeline::{Inputs, RunResult, RunStatus, TaskOutcome};
use crate::planning::Task;

/// Everything that decides `evaluate`'s outputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvaluateRequest {
    /// Scene, tasks, grasps, gravity.
    pub runs: RunSet,
    /// Integral or L2 norm for the comparison.
    pub norm: Norm,
    /// Print the summary as JSON on stdout instead of the tables.
    pub json: bool,
}

/// `evaluate` ready to run: the analytic pipeline of every (task, grasp).
pub struct Evaluation {
    base: Prepared<EvaluateRequest>,
    gates: Option<Gates>,
}

impl Evaluation {
    /// The same study with regression gates (`--check`): its finish fails (exit 1) when one fails.
    pub fn checked(mut self, source: Option<&GateSource>) -> StudyResult<Evaluation> {
        self.gates = source.map(|c| gate_spec(c, &self.base.inputs)).transpose()?;
        Ok(self)
    }
}

impl Study for Evaluation {
    const NAME: &'static str = "evaluate";
    const WRITES_PER_UNIT: bool = true;
    const UNITS: &'static str = "runs";
    type Request = EvaluateRequest;
    type Result = RunResult;
    type Output = ();

    fn prepare(request: &EvaluateRequest) -> StudyResult<Evaluation> {
        Ok(Evaluation { base: Prepared::load(request, &request.runs, Vec::new())?, gates: None })
    }
    fn prepared(&self) -> &Prepared<EvaluateRequest> {
        &self.base
    }
    fn unit_count(&self) -> usize {
        self.base.inputs.pairs().len()
    }
    fn folders(&self) -> Vec<&'static str> {
        vec!["report", "waypoints"]
    }
    fn progress(&self, selected: usize) -> (u64, &'static str) {
        (selected as u64, "evaluating")
    }
    fn stopped(&self, _: Option<Shard>) -> String {
        "evaluate interrupted: nothing was written".into()
    }
    fn evaluate(&self, selected: &[usize], out: &Path, progress: &(dyn Fn() + Sync)) -> StudyResult<Vec<RunResult>> {
        let joints = self.base.inputs.setup.chain.joint_names();
        evaluate_pairs(&self.base.inputs, selected, &|task, run| {
            write_waypoints(out, &self.base.inputs, &joints, task, run)?;
            progress();
            Ok(())
        })
    }
    fn finish(&self, runs: Vec<RunResult>, out: &Path, console: &Console) -> StudyResult<()> {
        let (inputs, norm) = (&self.base.inputs, self.base.request.norm);
        let outcomes = outcomes(inputs, runs, norm);
        let interrupted = any_interrupted(&outcomes);
        let figures = write_evaluation(inputs, &outcomes, norm, out, interrupted)?;
        write_page(inputs, &outcomes, &figures, None, out)?;
        let md = markdown::evaluation_report(inputs, &outcomes, norm, interrupted);
        let report_md = out.join("report").join("report.md");
        write_bytes(&report_md, md.as_bytes())?;
        if self.base.request.json {
            // The summary on stdout whatever the console (the command makes it quiet for JSON).
            print!("{}", pretty(&json::run_summary(inputs, &outcomes, norm, interrupted))?);
        } else {
            let mut text = markdown::tables(inputs, &outcomes, norm);
            if !inputs.setup.scene.has_gripper {
                text.push_str(&format!("{}\n", markdown::NO_GRIPPER));
            }
            console.say(&format!("{text}wrote {}\n", report_md.display()));
        }
        if interrupted {
            let runs = outcomes.iter().flat_map(|o| &o.runs);
            let done = runs.clone().filter(|r| r.status != RunStatus::Interrupted).count();
            return Err(Interrupted(format!(
                "evaluate interrupted: {done} of {} runs finished and were written; {} lists every run's status",
                runs.count(),
                out.join("report").join("summary.json").display()
            ))
            .into());
        }
        if let Some((spec, source)) = &self.gates {
            let report = crate::gates::evaluate(spec, "evaluate", source, inputs, &outcomes, None);
            finish_gates(&report, out, console)?;
        }
        Ok(())
    }
}

/// `waypoints/<task>_gNN.csv` of a finished run (none for a run that did not get that far).
pub(crate) fn write_waypoints(
    out: &Path,
    inputs: &Inputs,
    joints: &[&str],
    task: &Task,
    run: &RunResult,
) -> StudyResult<()> {
    if !run.waypoints.is_empty() {
        let path = out.join("waypoints").join(format!("{}.csv", inputs.stem_of(&task.name, run.grasp)));
        write_atomic(&path, |w| csv::waypoints(w, joints, run))?;
    }
    Ok(())
}

/// A task's name and the figures its page shows (stem, SVG text).
pub(crate) type PageFigures = (String, Vec<(String, String)>);

/// The outputs of an evaluation beside the waypoint CSVs (written as each run
/// finishes) and report.md: the run summary (JSON and CSV) and the figures of every task.
/// `interrupted` is what summary.json says: a run of the set was stopped.
pub(crate) fn write_evaluation(
    inputs: &Inputs,
    outcomes: &[TaskOutcome],
    norm: Norm,
    out: &Path,
    interrupted: bool,
) -> StudyResult<Vec<PageFigures>> {
    let joints = inputs.setup.chain.joint_names();
    let report = out.join("report");
    let summary = json::run_summary(inputs, outcomes, norm, interrupted);
    write_bytes(&report.join("summary.json"), pretty(&summary)?.as_bytes())?;
    write_atomic(&report.join("summary.csv"), |w| csv::run_summary(w, outcomes, &joints))?;
    // Each task's figures are independent files: drawn in parallel.
    outcomes
        .par_iter()
        .map(|o| -> StudyResult<PageFigures> {
            let name = &o.task.name;
            let numbers: Vec<usize> = o.runs.iter().map(|r| r.grasp).collect();
            let rows: Vec<Vec<f64>> =
                o.runs.iter().map(|r| r.waypoints.iter().map(|w| w.effective_mass).collect()).collect();
            let figures = [
                (
                    format!("{name}_effective_mass"),
                    plots::effective_mass_heatmap(
                        &format!("{name}: effective mass along the trajectory (kg)"),
                        &numbers,
                        &rows,
                    ),
                ),
                (
                    format!("{name}_effective_mass_relative"),
                    plots::relative_effective_mass_heatmap(
                        &format!("{name}: effective mass relative to the mean over grasps"),
                        &numbers,
                        &rows,
                    ),
                ),
                (
                    format!("{name}_metrics"),
                    plots::normalised_metrics(
                        &markdown::metrics_figure_title(inputs, o.task, norm),
                        &numbers,
                        &o.selection.normalised,
                    ),
                ),
                (
                    format!("{name}_safe_speed"),
                    plots::safe_speed(
                        &format!(
                            "{name}: speed of the grasp frame and the permissible speed near people (ISO/TS 15066)"
                        ),
                        &numbers,
                        &o.runs,
                    ),
                ),
                (
                    format!("{name}_safe_time"),
                    plots::safe_time(
                        &format!("{name}: shortest task duration within the permissible speed"),
                        &numbers,
                        &o.runs,
                        o.task.duration(),
                    ),
                ),
            ];
            // The page shows the metrics, the effective mass and the safe speed.
            let mut shown = Vec::new();
            for (stem, fig) in figures {
                let fig = drawn(&stem, fig)?;
                write_figure(&report, &stem, &fig)?;
                if stem.ends_with("_metrics") || stem.ends_with("_effective_mass") || stem.ends_with("_safe_speed") {
                    shown.push((stem, fig.svg));
                }
            }
            Ok((name.clone(), shown))
        })
        .collect()
}

/// `report/index.html` ([`crate::export::html::index`]), written atomically.
pub(crate) fn write_page(
    inputs: &Inputs,
    outcomes: &[TaskOutcome],
    figures: &[PageFigures],
    sims: Option<&[crate::sim::SimSummary]>,
    out: &Path,
) -> StudyResult<()> {
    let recordings: Vec<(String, usize, String)> = sims
        .unwrap_or_default()
        .iter()
        .map(|m| (m.task.clone(), m.grasp, format!("{}.mcap", inputs.stem_of(&m.task, m.grasp))))
        .filter(|(_, _, f)| out.join(f).is_file())
        .collect();
    let page = crate::export::html::index(inputs, outcomes, figures, sims, &recordings);
    write_bytes(&out.join("report").join("index.html"), page.as_bytes())?;
    Ok(())
}
