//! `postgrasp sweep`, the main job: the analytic evaluation of every (task,
//! grasp) as `evaluate` does it, then a simulation of each run, compared with
//! it. Each run is computed once: the recordings carry the analytic run just
//! evaluated, and the torque figure comes from the simulated run itself.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::evaluate::{write_evaluation, write_page, write_waypoints};
use super::simulate::{simulate_all, write_layout, write_simulation_report, SimOutputs, Simulated};
use super::{finish_gates, gate_spec, shard, Console, GateSource, Gates, Prepared, RunSet, Shard, Study};
use crate::error::{BadInput, Interrupted, StudyResult};
use crate::export::markdown;
use crate::metrics::objective::Norm;
use crate::output::write_bytes;
use crate::pipeline::sweep::{any_interrupted, evaluate_pairs, outcomes};
use crate::pipeline::RunResult;
use crate::sim::{SimOptions, SimStatus, SimSummary};

/// Everything that decides `sweep`'s outputs (what every shard of a split shares).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepRequest {
    /// The scene, tasks and grasps.
    pub runs: RunSet,
    /// What to write for every simulated run.
    pub outputs: SimOutputs,
}

/// `sweep` ready to run.
pub struct Sweep {
    base: Prepared<SweepRequest>,
    gates: Option<Gates>,
}

impl Sweep {
    /// The same study with regression gates (`--check`) for a whole run set,
    /// not a shard: its finish fails (exit 1) when one fails.
    pub fn checked(mut self, source: Option<&GateSource>, shard: Option<Shard>) -> StudyResult<Sweep> {
        if source.is_some() && shard.is_some() {
            return Err(
                BadInput("--check applies to a whole run set: check the merged result, not a shard".into()).into()
            );
        }
        self.gates = source.map(|c| gate_spec(c, &self.base.inputs)).transpose()?;
        Ok(self)
    }

    /// The per-run files of one (task, grasp), relative to the output directory.
    fn run_files(&self, unit: usize) -> Vec<PathBuf> {
        let (t, g) = self.base.inputs.pairs()[unit];
        let stem = self.base.inputs.stem(&self.base.inputs.tasks[t].name, &self.base.inputs.grasps[g]);
        let mut files = vec![PathBuf::from("waypoints").join(format!("{stem}.csv"))];
        if self.base.request.outputs.step_logs {
            files.push(PathBuf::from("sim").join(format!("{stem}.csv")));
        }
        if self.base.request.outputs.record {
            files.push(PathBuf::from(format!("{stem}.mcap")));
        }
        files
    }
}

/// One (task, grasp) of a sweep: the analytic run, the simulated one, and the
/// per-run files the shard wrote (path relative to its output folder, size in
/// bytes, SHA-256), which `merge` verifies before it copies them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepUnit {
    run: RunResult,
    simulated: Simulated,
    files: Vec<(String, u64, String)>,
}

impl Study for Sweep {
    const NAME: &'static str = "sweep";
    const WRITES_PER_UNIT: bool = true;
    const UNITS: &'static str = "runs";
    type Request = SweepRequest;
    type Result = SweepUnit;
    type Output = ();

    fn prepare(request: &SweepRequest) -> StudyResult<Sweep> {
        let base = Prepared::load(request, &request.runs, Vec::new())?;
        base.inputs.check_simulation(SimOptions::default().world.dt)?;
        Ok(Sweep { base, gates: None })
    }
    fn prepared(&self) -> &Prepared<SweepRequest> {
        &self.base
    }
    fn unit_count(&self) -> usize {
        self.base.inputs.pairs().len()
    }
    fn folders(&self) -> Vec<&'static str> {
        let mut folders = vec!["report", "waypoints"];
        folders.extend(self.base.request.outputs.folders());
        folders
    }
    fn progress(&self, selected: usize) -> (u64, &'static str) {
        (2 * selected as u64, "sweep")
    }
    fn stopped(&self, shard: Option<Shard>) -> String {
        match shard {
            Some(s) => format!("sweep shard {}/{} interrupted: no shard file written", s.k, s.n),
            None => "sweep interrupted: nothing was written".into(),
        }
    }
    fn evaluate(&self, selected: &[usize], out: &Path, progress: &(dyn Fn() + Sync)) -> StudyResult<Vec<SweepUnit>> {
        let inputs = &self.base.inputs;
        let joints = inputs.setup.chain.joint_names();
        let runs = evaluate_pairs(inputs, selected, &|task, run| {
            write_waypoints(out, inputs, &joints, task, run)?;
            progress();
            Ok(())
        })?;
        let analytic: Vec<&RunResult> = runs.iter().collect();
        let simulated = simulate_all(inputs, selected, &analytic, out, &self.base.request.outputs, progress)?;
        Ok(runs
            .into_iter()
            .zip(simulated)
            .map(|(run, simulated)| SweepUnit { run, simulated, files: Vec::new() })
            .collect())
    }
    fn for_shard(&self, selected: &[usize], mut units: Vec<SweepUnit>, out: &Path) -> StudyResult<Vec<SweepUnit>> {
        for (&unit, u) in selected.iter().zip(&mut units) {
            for f in self.run_files(unit) {
                let path = out.join(&f);
                if path.exists() {
                    let bytes =
                        std::fs::read(&path).map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
                    u.files.push((f.display().to_string(), bytes.len() as u64, shard::sha256_hex(&bytes)));
                }
            }
        }
        Ok(units)
    }
    /// Each run's files copied from the shard that ran it, every one verified
    /// before anything is copied, and again as it is copied.
    fn adopt(&self, units: &[SweepUnit], sources: &[PathBuf], out: &Path) -> StudyResult<()> {
        let verified = |source: &Path,
                        from: &Path,
                        (f, size, digest): &(String, u64, String)|
         -> StudyResult<Vec<u8>> {
            let src = from.join(f);
            let bytes = std::fs::read(&src).map_err(|e| {
                BadInput(format!("{}: cannot read {f}, which the shard {} lists: {e}", src.display(), source.display()))
            })?;
            if bytes.len() as u64 != *size || shard::sha256_hex(&bytes) != *digest {
                return Err(BadInput(format!(
                    "{}: not the file the shard {} wrote ({} bytes, {size} listed, or another SHA-256): merge refuses it",
                    src.display(),
                    source.display(),
                    bytes.len()
                ))
                .into());
            }
            Ok(bytes)
        };
        for copy in [false, true] {
            for (unit, source) in sources.iter().enumerate() {
                let from = source.parent().and_then(Path::parent).unwrap_or(Path::new("."));
                let expected: Vec<String> = self.run_files(unit).iter().map(|f| f.display().to_string()).collect();
                for file in &units[unit].files {
                    if !expected.contains(&file.0) {
                        return Err(
                            BadInput(format!("{}: lists {}, not a file of its run", source.display(), file.0)).into()
                        );
                    }
                    let bytes = verified(source, from, file)?;
                    if copy {
                        write_bytes(&out.join(&file.0), &bytes)?;
                    }
                }
            }
        }
        Ok(())
    }
    /// The summaries, report, figures and layout from every run (in pair order).
    fn finish(&self, units: Vec<SweepUnit>, out: &Path, console: &Console) -> StudyResult<()> {
        let inputs = &self.base.inputs;
        let (runs, mut simulated): (Vec<RunResult>, Vec<Simulated>) =
            units.into_iter().map(|u| (u.run, u.simulated)).unzip();
        write_layout(inputs, &simulated, out)?;
        let outcomes = outcomes(inputs, runs, Norm::Integral);
        let margins: std::collections::HashMap<(&str, usize), Option<f64>> = outcomes
            .iter()
            .flat_map(|o| {
                o.runs.iter().map(|r| ((r.task.as_str(), r.grasp), r.metrics.as_ref().and_then(|m| m.grip_margin)))
            })
            .collect();
        for s in &mut simulated {
            let margin = margins.get(&(s.summary.task.as_str(), s.summary.grasp)).copied().flatten();
            s.summary.compare_grip(margin);
        }
        let summaries: Vec<&SimSummary> = simulated.iter().map(|s| &s.summary).collect();
        let interrupted = any_interrupted(&outcomes) || summaries.iter().any(|s| s.status == SimStatus::Interrupted);
        let figures = write_evaluation(inputs, &outcomes, Norm::Integral, out, interrupted)?;
        let mut md = markdown::evaluation_report(inputs, &outcomes, Norm::Integral, interrupted);
        md.push_str(&write_simulation_report(inputs, &simulated, out)?);
        let agreement = crate::sim::grip::GripAgreement::of(summaries.iter().map(|&s| (s.grip_margin, s)))
            .map(|a| markdown::grip_agreement_line(&a));
        if let Some(line) = &agreement {
            md.push_str(&format!("\n{line}\n"));
        }
        let summaries: Vec<SimSummary> = simulated.into_iter().map(|s| s.summary).collect();
        write_page(inputs, &outcomes, &figures, Some(&summaries), out)?;
        let report = out.join("report").join("report.md");
        write_bytes(&report, md.as_bytes())?;
        let mut text = markdown::tables(inputs, &outcomes, Norm::Integral);
        text.push_str("\nsimulation (rapier3d-f64, dt = 1 ms, computed torque):\n");
        text.push_str(&markdown::sim_comparison_table(&summaries));
        let mut counts = std::collections::BTreeMap::new();
        for s in &summaries {
            *counts.entry(s.status.label()).or_insert(0) += 1;
        }
        let c: Vec<String> = counts.iter().map(|(k, v)| format!("{v} {k}")).collect();
        text.push_str(&format!("{} simulated runs: {}\n", summaries.len(), c.join(", ")));
        if let Some(line) = &agreement {
            text.push_str(&format!("{line}\n"));
        }
        if !inputs.setup.scene.has_gripper {
            text.push_str(&format!("{}\n", markdown::NO_GRIPPER));
        }
        text.push_str(&format!("wrote {}\n", report.display()));
        console.say(&text);
        if interrupted {
            let done = summaries.iter().filter(|s| s.status != SimStatus::Interrupted).count();
            return Err(Interrupted(format!(
                "sweep interrupted: {done} of {} simulated runs finished and were written; the summaries in {} list every run's status",
                summaries.len(),
                out.join("report").display()
            ))
            .into());
        }
        if let Some((spec, source)) = &self.gates {
            let report = crate::gates::evaluate(spec, "sweep", source, inputs, &outcomes, Some(&summaries));
            finish_gates(&report, out, console)?;
        }
        Ok(())
    }
}
