//! `postgrasp evaluate`: the paper pipeline for every (task, grasp), with the
//! per-task comparison, waypoint CSVs, a JSON/CSV summary, report.md and figures.

use std::io::Write;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::commands::{progress_bar, write_figure};
use crate::error::Interrupted;
use crate::export::{csv, json, markdown, plots};
use crate::metrics::selection::Norm;
use crate::output::{prepare_out_dir, write_atomic, write_bytes};
use crate::pipeline::{evaluate_all, InputSpec, Inputs, RunResult, RunStatus, TaskOutcome};
use crate::planning::Task;

/// What `evaluate` runs and where it writes.
#[derive(Clone, Debug)]
pub struct EvaluateOptions {
    /// Scene, tasks, grasps, gravity.
    pub inputs: InputSpec,
    /// Output directory (`waypoints/`, `report/`).
    pub out: PathBuf,
    /// Integral or L2 norm for the comparison.
    pub norm: Norm,
    /// Print nothing but errors.
    pub quiet: bool,
    /// Print the summary as JSON on stdout.
    pub json: bool,
    /// Evaluate regression gates (`--check`): exit 1 when one fails.
    pub check: Option<super::GateSource>,
}

/// Run `evaluate`.
pub fn run(opts: &EvaluateOptions) -> anyhow::Result<()> {
    let inputs = Inputs::load(&opts.inputs)?;
    let gates = opts.check.as_ref().map(|c| super::gate_spec(c, &inputs)).transpose()?;
    let _lock = prepare_out_dir(&opts.out, &["report", "waypoints"])?;
    let total = (inputs.tasks.len() * inputs.grasps.len()) as u64;
    let pb = progress_bar(total, opts.quiet || opts.json, "evaluating");
    let joints = inputs.setup.chain.joint_names();
    let outcomes = evaluate_all(&inputs, opts.norm, &|task, run| {
        write_waypoints(&opts.out, &inputs, &joints, task, run)?;
        pb.inc(1);
        Ok(())
    })?;
    pb.finish_and_clear();
    crate::pipeline::interrupt::test_point("runs_done");
    let interrupted = crate::pipeline::sweep::any_interrupted(&outcomes);
    let figures = write_evaluation(&inputs, &outcomes, opts.norm, &opts.out, interrupted)?;
    write_page(&inputs, &outcomes, &figures, None, &opts.out)?;
    let md = markdown::evaluation_report(&inputs, &outcomes, opts.norm, interrupted);
    let report_md = opts.out.join("report").join("report.md");
    write_bytes(&report_md, md.as_bytes())?;
    let mut stdout = std::io::stdout().lock();
    if opts.json {
        serde_json::to_writer_pretty(&mut stdout, &json::run_summary(&inputs, &outcomes, opts.norm, interrupted))?;
        writeln!(stdout)?;
    } else if !opts.quiet {
        write!(stdout, "{}", markdown::tables(&inputs, &outcomes, opts.norm))?;
        if !inputs.setup.scene.has_gripper {
            writeln!(stdout, "{}", markdown::NO_GRIPPER)?;
        }
        writeln!(stdout, "wrote {}", report_md.display())?;
    }
    if interrupted {
        let runs = outcomes.iter().flat_map(|o| &o.runs);
        let done = runs.clone().filter(|r| r.status != RunStatus::Interrupted).count();
        anyhow::bail!(Interrupted(format!(
            "evaluate interrupted: {done} of {} runs finished and were written; {} lists every run's status",
            runs.count(),
            opts.out.join("report").join("summary.json").display()
        )));
    }
    if let Some((spec, source)) = gates {
        let report = crate::gates::evaluate(&spec, "evaluate", &source, &inputs, &outcomes, None);
        super::finish_gates(&report, &opts.out, opts.quiet || opts.json)?;
    }
    Ok(())
}

/// `waypoints/<task>_gNN.csv` of a finished run (none for a run that did not get that far).
pub(crate) fn write_waypoints(
    out: &Path,
    inputs: &Inputs,
    joints: &[&str],
    task: &Task,
    run: &RunResult,
) -> anyhow::Result<()> {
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
) -> anyhow::Result<Vec<PageFigures>> {
    let joints = inputs.setup.chain.joint_names();
    let report = out.join("report");
    let summary = json::run_summary(inputs, outcomes, norm, interrupted);
    write_bytes(&report.join("summary.json"), json::to_pretty(&summary)?.as_bytes())?;
    write_atomic(&report.join("summary.csv"), |w| csv::run_summary(w, outcomes, &joints))?;
    // Each task's figures are independent files: drawn in parallel.
    outcomes
        .par_iter()
        .map(|o| -> anyhow::Result<PageFigures> {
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
                let fig = fig.map_err(|e| anyhow::anyhow!("drawing {stem}: {e}"))?;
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
) -> anyhow::Result<()> {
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
