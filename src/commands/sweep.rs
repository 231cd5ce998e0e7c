//! `postgrasp sweep`, the main job: the analytic evaluation of every (task,
//! grasp) as `evaluate` does it, then a simulation of each run, compared with
//! it. Each run is computed once: the recordings carry the analytic run just
//! evaluated, and the torque figure comes from the simulated run itself.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::commands::evaluate::{write_evaluation, write_page, write_waypoints};
use crate::commands::{progress_bar, write_figure};
use crate::error::{BadInput, Interrupted};
use crate::export::{csv, json, markdown, plots};
use crate::metrics::selection::Norm;
use crate::output::{prepare_out_dir, write_atomic, write_bytes};
use crate::pipeline::shard::{self, Shard};
use crate::pipeline::sweep::{evaluate_pairs, outcomes};
use crate::pipeline::{interrupt, InputSpec, Inputs, RunResult};
use crate::planning::{GraspModel, Limits};
use crate::record::{write_recording, RecordingInputs};
use crate::sim::{simulate_run, SimOptions, SimStatus, SimSummary, TorqueTrace};

/// Everything that decides `sweep`'s outputs (what every shard of a split shares).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepRequest {
    /// Scene file (`None`: the embedded paper scene).
    pub scene: Option<PathBuf>,
    /// Task files (empty: the embedded paper tasks).
    pub tasks: Vec<PathBuf>,
    /// The grasps, as `--grasps` takes them (`paper`, `paper:1,4`, `dense:..`, a file).
    pub grasps: String,
    /// Override of the scene's gravity.
    pub gravity: Option<bool>,
    /// Override of the scene's grasp model.
    pub grasp_model: Option<GraspModel>,
    /// `--allow-large`.
    pub allow_large: bool,
    /// Write an MCAP recording of every simulated run.
    pub record: bool,
    /// Write the per-step simulation CSV of every run (`sim/<task>_gNN.csv`).
    pub step_logs: bool,
}

impl SweepRequest {
    fn spec(&self) -> anyhow::Result<InputSpec> {
        Ok(InputSpec {
            scene: self.scene.clone(),
            tasks: self.tasks.clone(),
            grasps: self.grasps.parse().map_err(|e: String| BadInput(format!("--grasps: {e}")))?,
            gravity: self.gravity,
            grasp_model: self.grasp_model,
            limits: Limits { allow_large: self.allow_large, ..Limits::default() },
        })
    }
}

/// What `sweep` runs and where it writes.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// What decides the outputs.
    pub request: SweepRequest,
    /// Output directory.
    pub out: PathBuf,
    /// Print nothing but errors.
    pub quiet: bool,
    /// Run only this slice of the (task, grasp) runs and write a shard file.
    pub shard: Option<Shard>,
    /// Evaluate regression gates (`--check`): exit 1 when one fails.
    pub check: Option<super::GateSource>,
}

/// What to write for each simulated run.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SimOutputs {
    pub record: bool,
    pub step_logs: bool,
}

/// A simulated run's summary, and its torque trace when it ended `ok`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Simulated {
    pub summary: SimSummary,
    pub trace: Option<TorqueTrace>,
    /// A recording of it was written.
    pub recorded: bool,
}

/// Simulate the (task, grasp) pairs `selected` (indices into
/// [`Inputs::pairs`]) in parallel, writing each run's files as it finishes;
/// `analytic[i]` is the analytic run of `selected[i]` (for the recording).
pub(crate) fn simulate_all(
    inputs: &Inputs,
    selected: &[usize],
    analytic: &[&RunResult],
    out: &Path,
    outputs: SimOutputs,
    progress: &(dyn Fn() + Sync),
) -> anyhow::Result<Vec<Simulated>> {
    let joints = inputs.setup.chain.joint_names();
    let setup = &inputs.setup;
    let pairs = inputs.pairs();
    let simulated: Vec<Simulated> = selected
        .par_iter()
        .enumerate()
        .map(|(i, &unit)| -> anyhow::Result<Simulated> {
            let (t, g) = pairs[unit];
            let (task, grasp) = (&inputs.tasks[t], &inputs.grasps[g]);
            let r = simulate_run(setup, task, grasp, &SimOptions::default())?;
            let stem = inputs.stem(&task.name, grasp);
            if !r.log.is_empty() {
                if outputs.step_logs {
                    write_atomic(&out.join("sim").join(format!("{stem}.csv")), |w| csv::sim_steps(w, &joints, &r))?;
                }
                if outputs.record {
                    let rec = RecordingInputs::of(setup, task, Some(analytic[i]));
                    write_recording(&out.join(format!("{stem}.mcap")), &rec, &r)?;
                }
            }
            progress();
            let trace = (r.summary.status == SimStatus::Ok && !r.log.is_empty()).then(|| r.torque_trace(10));
            Ok(Simulated { summary: r.summary, trace, recorded: outputs.record && !r.log.is_empty() })
        })
        .collect::<anyhow::Result<_>>()?;
    Ok(simulated)
}

/// The Foxglove layout for the robot's joints, beside its recordings, when any was written.
pub(crate) fn write_layout(inputs: &Inputs, simulated: &[Simulated], out: &Path) -> anyhow::Result<()> {
    if simulated.iter().any(|s| s.recorded) {
        let (setup, scene) = (&inputs.setup, &inputs.setup.scene);
        let target: [f64; 3] = scene.object.base_from_object.translation.vector.into();
        let layout = crate::record::layout_json(&setup.tree, &setup.chain, scene.table.top(), target);
        write_bytes(&out.join(format!("{}.layout.json", setup.tree.name)), layout.as_bytes())?;
    }
    Ok(())
}

/// The run the torque figure shows: the first task's middle grasp if it ended
/// ok, else the first run that did.
fn showcase(traces: &[Option<TorqueTrace>], grasps: usize) -> Option<&TorqueTrace> {
    traces.get(grasps / 2).and_then(Option::as_ref).or_else(|| traces.iter().find_map(Option::as_ref))
}

/// Summaries and torque traces apart.
pub(crate) fn split(simulated: Vec<Simulated>) -> (Vec<SimSummary>, Vec<Option<TorqueTrace>>) {
    simulated.into_iter().map(|s| (s.summary, s.trace)).unzip()
}

/// `report/sim_summary.csv|json`, the torque figure, and the simulation section of report.md.
pub(crate) fn write_simulation_report(
    inputs: &Inputs,
    summaries: &[SimSummary],
    traces: &[Option<TorqueTrace>],
    out: &Path,
) -> anyhow::Result<String> {
    let joints = inputs.setup.chain.joint_names();
    let report = out.join("report");
    write_atomic(&report.join("sim_summary.csv"), |w| csv::sim_summary(w, summaries, &joints))?;
    write_bytes(&report.join("sim_summary.json"), json::to_pretty(summaries)?.as_bytes())?;
    let mut figure = None;
    if let Some(tr) = showcase(traces, inputs.grasps.len()) {
        let title = format!("{} grasp {}: applied torque (simulation) vs analytic feed-forward", tr.task, tr.grasp);
        let fig = plots::torque_comparison(&title, &joints, &tr.t, &tr.applied, &tr.analytic)
            .map_err(|e| anyhow::anyhow!("drawing the torque comparison: {e}"))?;
        let stem = format!("sim_torques_{}", inputs.stem_of(&tr.task, tr.grasp));
        write_figure(&report, &stem, &fig)?;
        figure = Some((title, stem));
    }
    Ok(markdown::simulation_report(inputs, summaries, figure.as_ref().map(|(t, s)| (t.as_str(), s.as_str()))))
}

/// One (task, grasp) of a sweep: the analytic run, the simulated one, and the
/// per-run files the shard wrote (path relative to its output folder, size in
/// bytes, SHA-256), which `merge` verifies before it copies them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct SweepUnit {
    run: RunResult,
    simulated: Simulated,
    files: Vec<(String, u64, String)>,
}

/// The per-run files of `unit` that exist under `out`, with their sizes and digests.
fn listed_files(
    request: &SweepRequest,
    inputs: &Inputs,
    unit: usize,
    out: &Path,
) -> anyhow::Result<Vec<(String, u64, String)>> {
    let mut listed = Vec::new();
    for f in run_files(request, inputs, unit) {
        let path = out.join(&f);
        if path.exists() {
            let bytes = std::fs::read(&path).map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
            listed.push((f.display().to_string(), bytes.len() as u64, shard::sha256_hex(&bytes)));
        }
    }
    Ok(listed)
}

fn load(request: &SweepRequest) -> anyhow::Result<(Inputs, Vec<(String, u64)>)> {
    let spec = request.spec()?;
    let inputs = Inputs::load(&spec)?;
    inputs.check_simulation(SimOptions::default().world.dt)?;
    let digests = super::input_digests(&inputs, &spec.grasps, Vec::new())?;
    Ok((inputs, digests))
}

/// The per-run files of one (task, grasp) that `request` writes, relative to the output directory.
fn run_files(request: &SweepRequest, inputs: &Inputs, unit: usize) -> Vec<PathBuf> {
    let (t, g) = inputs.pairs()[unit];
    let stem = inputs.stem(&inputs.tasks[t].name, &inputs.grasps[g]);
    let mut files = vec![PathBuf::from("waypoints").join(format!("{stem}.csv"))];
    if request.step_logs {
        files.push(PathBuf::from("sim").join(format!("{stem}.csv")));
    }
    if request.record {
        files.push(PathBuf::from(format!("{stem}.mcap")));
    }
    files
}

/// Run `sweep`.
pub fn run(opts: &SweepOptions) -> anyhow::Result<()> {
    let r = &opts.request;
    let (inputs, digests) = load(r)?;
    if opts.check.is_some() && opts.shard.is_some() {
        anyhow::bail!(BadInput("--check applies to a whole run set: check the merged result, not a shard".into()));
    }
    let gates = opts.check.as_ref().map(|c| super::gate_spec(c, &inputs)).transpose()?;
    let mut subs = vec!["report", "waypoints"];
    if r.step_logs {
        subs.push("sim");
    }
    if opts.shard.is_some() {
        subs[0] = "shards";
    }
    let _lock = prepare_out_dir(&opts.out, &subs)?;
    let count = inputs.pairs().len();
    let selected: Vec<usize> = opts.shard.map_or_else(|| (0..count).collect(), |s| s.select(count));
    let pb = progress_bar(2 * selected.len() as u64, opts.quiet, "sweep");
    let joints = inputs.setup.chain.joint_names();
    let runs = evaluate_pairs(&inputs, &selected, &|task, run| {
        write_waypoints(&opts.out, &inputs, &joints, task, run)?;
        pb.inc(1);
        Ok(())
    })?;
    let analytic: Vec<&RunResult> = runs.iter().collect();
    let outputs = SimOutputs { record: r.record, step_logs: r.step_logs };
    let simulated = simulate_all(&inputs, &selected, &analytic, &opts.out, outputs, &|| pb.inc(1))?;
    pb.finish_and_clear();
    interrupt::test_point("runs_done");
    if let Some(s) = opts.shard {
        if interrupt::requested() {
            anyhow::bail!(Interrupted(format!("sweep shard {}/{} interrupted: no shard file written", s.k, s.n)));
        }
        let mut results = Vec::with_capacity(selected.len());
        for (&unit, (run, simulated)) in selected.iter().zip(runs.into_iter().zip(simulated)) {
            let files = listed_files(r, &inputs, unit, &opts.out)?;
            results.push((unit, SweepUnit { run, simulated, files }));
        }
        let path = shard::save(&opts.out, "sweep", r, digests, s, count, results)?;
        if !opts.quiet {
            println!("shard {}/{}: {} of {count} runs; wrote {}", s.k, s.n, selected.len(), path.display());
        }
        return Ok(());
    }
    finish(&inputs, runs, simulated, &opts.out, opts.quiet, gates.as_ref())
}

/// Merge a split of `sweep` shards into `out`: each run's files copied from the
/// shard that ran it, then the summaries, report and figures.
pub fn merge(paths: &[PathBuf], out: &Path, quiet: bool) -> anyhow::Result<()> {
    let merged = shard::read_split::<SweepUnit>(paths)?;
    let request: SweepRequest = shard::decode(&merged.request)?;
    let (inputs, digests) = load(&request)?;
    shard::check_inputs(&merged.inputs, &digests)?;
    if merged.results.len() != inputs.pairs().len() {
        anyhow::bail!(BadInput("the shards were run on other tasks or grasps".into()));
    }
    let mut subs = vec!["report", "waypoints"];
    if request.step_logs {
        subs.push("sim");
    }
    let _lock = prepare_out_dir(out, &subs)?;
    // Every listed file is verified before anything is copied, and again as it is copied.
    let verified = |source: &Path, from: &Path, (f, size, digest): &(String, u64, String)| -> anyhow::Result<Vec<u8>> {
        let src = from.join(f);
        let bytes = std::fs::read(&src).map_err(|e| {
            BadInput(format!("{}: cannot read {f}, which the shard {} lists: {e}", src.display(), source.display()))
        })?;
        if bytes.len() as u64 != *size || shard::sha256_hex(&bytes) != *digest {
            anyhow::bail!(BadInput(format!(
                "{}: not the file the shard {} wrote ({} bytes, {size} listed, or another SHA-256): merge refuses it",
                src.display(),
                source.display(),
                bytes.len()
            )));
        }
        Ok(bytes)
    };
    for copy in [false, true] {
        for (unit, source) in merged.sources.iter().enumerate() {
            let from = source.parent().and_then(Path::parent).unwrap_or(Path::new("."));
            let expected: Vec<String> =
                run_files(&request, &inputs, unit).iter().map(|f| f.display().to_string()).collect();
            for file in &merged.results[unit].files {
                if !expected.contains(&file.0) {
                    anyhow::bail!(BadInput(format!("{}: lists {}, not a file of its run", source.display(), file.0)));
                }
                let bytes = verified(source, from, file)?;
                if copy {
                    write_bytes(&out.join(&file.0), &bytes)?;
                }
            }
        }
    }
    let (runs, simulated) = merged.results.into_iter().map(|u| (u.run, u.simulated)).unzip();
    finish(&inputs, runs, simulated, out, quiet, None)
}

/// The summaries, report, figures and layout from every run (in pair order).
fn finish(
    inputs: &Inputs,
    runs: Vec<RunResult>,
    simulated: Vec<Simulated>,
    out: &Path,
    quiet: bool,
    gates: Option<&(crate::planning::checks::ChecksSpec, String)>,
) -> anyhow::Result<()> {
    write_layout(inputs, &simulated, out)?;
    let outcomes = outcomes(inputs, runs, Norm::Integral);
    let (summaries, traces) = split(simulated);
    let interrupted = crate::pipeline::sweep::any_interrupted(&outcomes)
        || summaries.iter().any(|s| s.status == SimStatus::Interrupted);
    let figures = write_evaluation(inputs, &outcomes, Norm::Integral, out, interrupted)?;
    let mut md = markdown::evaluation_report(inputs, &outcomes, Norm::Integral, interrupted);
    md.push_str(&write_simulation_report(inputs, &summaries, &traces, out)?);
    let margins: std::collections::HashMap<(&str, usize), Option<f64>> = outcomes
        .iter()
        .flat_map(|o| {
            o.runs.iter().map(|r| ((r.task.as_str(), r.grasp), r.metrics.as_ref().and_then(|m| m.grip_margin)))
        })
        .collect();
    let agreement = crate::sim::grip::GripAgreement::of(
        summaries.iter().map(|s| (margins.get(&(s.task.as_str(), s.grasp)).copied().flatten(), s)),
    )
    .map(|a| markdown::grip_agreement_line(&a));
    if let Some(line) = &agreement {
        md.push_str(&format!("\n{line}\n"));
    }
    write_page(inputs, &outcomes, &figures, Some(&summaries), out)?;
    let report = out.join("report").join("report.md");
    write_bytes(&report, md.as_bytes())?;
    if !quiet {
        print!("{}", markdown::tables(inputs, &outcomes, Norm::Integral));
        println!("\nsimulation (rapier3d-f64, dt = 1 ms, computed torque):");
        print!("{}", markdown::sim_comparison_table(&summaries));
        let mut counts = std::collections::BTreeMap::new();
        for s in &summaries {
            *counts.entry(s.status.label()).or_insert(0) += 1;
        }
        let c: Vec<String> = counts.iter().map(|(k, v)| format!("{v} {k}")).collect();
        println!("{} simulated runs: {}", summaries.len(), c.join(", "));
        if let Some(line) = &agreement {
            println!("{line}");
        }
        if !inputs.setup.scene.has_gripper {
            println!("{}", markdown::NO_GRIPPER);
        }
        println!("wrote {}", report.display());
    }
    if interrupted {
        let done = summaries.iter().filter(|s| s.status != SimStatus::Interrupted).count();
        anyhow::bail!(Interrupted(format!(
            "sweep interrupted: {done} of {} simulated runs finished and were written; the summaries in {} list every run's status",
            summaries.len(),
            out.join("report").display()
        )));
    }
    if let Some((spec, source)) = gates {
        let report = crate::gates::evaluate(spec, "sweep", source, inputs, &outcomes, Some(&summaries));
        super::finish_gates(&report, out, quiet)?;
    }
    Ok(())
}
