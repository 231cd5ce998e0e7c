//! `postgrasp pareto`: the grasp candidates of one task compared as a
//! three-objective problem ([`crate::pipeline::selection`]): the scene's
//! grasps, the dense set of its `[grasp_space]`, or a candidate file, each
//! through the feasibility filter. Writes the report as JSON and CSV, three
//! figures, and prints it.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::commands::{progress_bar, write_figure};
use crate::error::{BadInput, Interrupted};
use crate::export::{csv, json, markdown, plots};
use crate::kinematics::ik::Integrator;
use crate::metrics::selection::{check_weights, Objective};
use crate::output::{prepare_out_dir, write_atomic, write_bytes};
use crate::pipeline::feasibility::CandidateOutcome;
use crate::pipeline::selection::{evaluate_candidates, pareto_report, ParetoReport, ReportContext};
use crate::pipeline::shard::{self, Shard};
use crate::pipeline::{interrupt, InputSpec, Inputs};
use crate::planning::{Grasp, GraspSelection, Limits};

/// Everything that decides `pareto`'s outputs (what every shard of a split shares).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParetoRequest {
    /// Scene file (`None`: the embedded paper scene).
    pub scene: Option<PathBuf>,
    /// Task file.
    pub task: PathBuf,
    /// `--grasps` as given.
    pub grasps: String,
    /// The objectives compared (two or more).
    pub objectives: Vec<Objective>,
    /// Weights of the weighted-sum choice, one per objective (`None`: all 1).
    pub weights: Option<Vec<f64>>,
    /// Override of the scene's gravity setting.
    pub gravity: Option<bool>,
    /// Override of the scene's IK integrator.
    pub integrator: Option<Integrator>,
    /// `--allow-large`.
    pub allow_large: bool,
}

/// What `pareto` compares and where it writes.
#[derive(Clone, Debug)]
pub struct ParetoOptions {
    /// What decides the outputs.
    pub request: ParetoRequest,
    /// Output directory (`report/pareto_<task>.*`).
    pub out: PathBuf,
    /// Print nothing but errors.
    pub quiet: bool,
    /// Run only this slice of the candidates and write a shard file.
    pub shard: Option<Shard>,
}

/// A comparison ready to run.
struct Prepared {
    inputs: Inputs,
    objectives: Vec<Objective>,
    weights: Vec<f64>,
    digests: Vec<(String, u64)>,
}

fn prepare(r: &ParetoRequest) -> anyhow::Result<Prepared> {
    let weights = check_weights(&r.objectives, r.weights.as_deref()).map_err(BadInput)?;
    let limits = Limits { allow_large: r.allow_large, ..Limits::default() };
    let selection: GraspSelection = r.grasps.parse().map_err(|e: String| BadInput(format!("--grasps: {e}")))?;
    let spec = InputSpec {
        scene: r.scene.clone(),
        tasks: vec![r.task.clone()],
        grasps: selection.clone(),
        gravity: r.gravity,
        grasp_model: None,
        limits,
    };
    let mut inputs = Inputs::load(&spec)?;
    if let Some(i) = r.integrator {
        inputs.setup.scene.ik.integrator = i;
    }
    inputs.setup.scene.require_gripper(crate::pipeline::selection::FILTER_NEEDS)?;
    super::check_grip_objective(&r.objectives, &inputs)?;
    let digests = super::input_digests(&inputs, &selection, Vec::new())?;
    Ok(Prepared { inputs, objectives: r.objectives.clone(), weights, digests })
}

/// What an interrupted `pareto` says.
const STOPPED: &str = "interrupted: no Pareto report written";

/// Run `pareto`.
pub fn run(opts: &ParetoOptions) -> anyhow::Result<()> {
    let p = prepare(&opts.request)?;
    let _lock = prepare_out_dir(&opts.out, &[if opts.shard.is_some() { "shards" } else { "report" }])?;
    let selected: Vec<usize> =
        opts.shard.map_or_else(|| (0..p.inputs.grasps.len()).collect(), |s| s.select(p.inputs.grasps.len()));
    // A shard's own candidates; the whole set as it is without a shard (no copy of millions).
    let shard_grasps: Vec<Grasp>;
    let mine: &[Grasp] = match opts.shard {
        Some(_) => {
            shard_grasps = selected.iter().map(|&i| p.inputs.grasps[i].clone()).collect();
            &shard_grasps
        }
        None => &p.inputs.grasps,
    };
    let (setup, task) = (&p.inputs.setup, &p.inputs.tasks[0]);
    let pb = progress_bar(mine.len() as u64, opts.quiet, "evaluating");
    let outcomes = super::or_stopped(evaluate_candidates(setup, task, mine, &|| pb.inc(1)), STOPPED)?;
    pb.finish_and_clear();
    interrupt::test_point("runs_done");
    if interrupt::requested() {
        anyhow::bail!(Interrupted(STOPPED.into()));
    }
    if let Some(s) = opts.shard {
        let path = shard::save(
            &opts.out,
            "pareto",
            &opts.request,
            p.digests.clone(),
            s,
            p.inputs.grasps.len(),
            selected.into_iter().zip(outcomes).collect(),
        )?;
        if !opts.quiet {
            println!(
                "shard {}/{}: {} of {} candidates; wrote {}",
                s.k,
                s.n,
                mine.len(),
                p.inputs.grasps.len(),
                path.display()
            );
        }
        return Ok(());
    }
    finish(&p, &outcomes, &opts.out, opts.quiet)
}

/// Merge a split of `pareto` shards into `out`.
pub fn merge(paths: &[PathBuf], out: &Path, quiet: bool) -> anyhow::Result<()> {
    let merged = shard::read_split::<CandidateOutcome>(paths)?;
    let request: ParetoRequest = shard::decode(&merged.request)?;
    let p = prepare(&request)?;
    shard::check_inputs(&merged.inputs, &p.digests)?;
    if merged.results.len() != p.inputs.grasps.len() {
        anyhow::bail!(BadInput("the shards were run on another candidate set".into()));
    }
    let _lock = prepare_out_dir(out, &["report"])?;
    finish(&p, &merged.results, out, quiet)
}

/// The report, its files and the printout from every candidate's outcome.
fn finish(p: &Prepared, outcomes: &[CandidateOutcome], out: &Path, quiet: bool) -> anyhow::Result<()> {
    let (setup, task) = (&p.inputs.setup, &p.inputs.tasks[0]);
    let context = ReportContext {
        grasp_set: p.inputs.grasp_set.clone(),
        objectives: p.objectives.clone(),
        weights: p.weights.clone(),
    };
    let report = pareto_report(setup, task, &p.inputs.grasps, outcomes, context);
    let dir = out.join("report");
    let stem = format!("pareto_{}", task.name);
    let json_path = dir.join(format!("{stem}.json"));
    write_bytes(&json_path, json::to_pretty(&report)?.as_bytes())?;
    write_atomic(&dir.join(format!("{stem}.csv")), |w| csv::pareto_candidates(w, &report))?;
    write_atomic(&dir.join(format!("{stem}_chosen.csv")), |w| csv::chosen_candidates(w, &report))?;
    for (kind, fig) in figures(&report, setup.scene.object.size.into()) {
        let fig = fig.map_err(|e| anyhow::anyhow!("drawing the Pareto {kind} figure: {e}"))?;
        write_figure(&dir, &format!("{stem}_{kind}"), &fig)?;
    }
    let title = format!("postgrasp pareto: {} on {} ({})", task.name, setup.scene.description, p.inputs.grasp_set);
    let page =
        crate::export::html::pareto_page(&serde_json::to_value(&report)?, setup.scene.object.size.into(), &title);
    write_bytes(&dir.join("index.html"), page.as_bytes())?;
    if !quiet {
        print!("{}", markdown::pareto_text(&report, task, &json_path));
    }
    Ok(())
}

/// The objective-space projections, parallel coordinates and the candidates on the object.
fn figures(r: &ParetoReport, size: [f64; 3]) -> [(&'static str, Result<plots::Figure, String>); 3] {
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
                size,
                &marks,
            ),
        ),
    ]
}
