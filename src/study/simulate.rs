//! `postgrasp simulate`: one (task, grasp) in the rapier world, compared with
//! the analytic core; its recording and, with `--step-logs`, its per-step CSV.
//! The simulation of a set of runs, shared with the sweep, is here too.

use std::path::Path;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{drawn, pretty, write_figure, Console, Prepared, RunSet, Shard, Study};
use crate::error::{BadInput, Failure, Interrupted, StudyResult};
use crate::export::{csv, markdown, plots};
use crate::output::{write_atomic, write_bytes};
use crate::pipeline::feasibility::TableClearance;
use crate::pipeline::{evaluate_run, Inputs, RunResult, RunStatus};
use crate::record::{write_recording, RecordingInputs};
use crate::sim::{simulate_feasible, SimOptions, SimStatus, SimSummary, TorqueTrace};

/// Everything that decides `simulate`'s outputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimulateRequest {
    /// The scene, the one task and the one grasp.
    pub runs: RunSet,
    /// What to write beside the summary.
    pub outputs: SimOutputs,
}

/// What to write for each simulated run.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SimOutputs {
    /// The MCAP recording (`<stem>.mcap`).
    pub record: bool,
    /// The per-step CSV (`sim/<stem>.csv`).
    pub step_logs: bool,
    /// Folders where the recordings look for the URDF's visual meshes first (`--mesh-path`).
    #[serde(default)]
    pub mesh_path: Vec<std::path::PathBuf>,
}

impl SimOutputs {
    /// The output folders they need.
    pub(crate) fn folders(&self) -> Vec<&'static str> {
        if self.step_logs {
            vec!["sim"]
        } else {
            Vec::new()
        }
    }
}

/// A simulated run's summary, and its torque trace when it ended `ok`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Simulated {
    /// How it went.
    pub summary: SimSummary,
    /// Applied against analytic torques, for the figure.
    pub trace: Option<TorqueTrace>,
    /// A recording of it was written.
    pub recorded: bool,
    /// Its step log was written.
    pub step_logged: bool,
}

/// `simulate` ready to run.
pub struct Simulation {
    base: Prepared<SimulateRequest>,
}

impl Study for Simulation {
    const NAME: &'static str = "simulate";
    const WRITES_PER_UNIT: bool = true;
    const UNITS: &'static str = "runs";
    type Request = SimulateRequest;
    type Result = (RunResult, Simulated);
    /// The run's summary and its files' stem.
    type Output = (SimSummary, String);

    fn prepare(request: &SimulateRequest) -> StudyResult<Simulation> {
        let base = Prepared::load(request, &request.runs, Vec::new())?;
        let inputs = &base.inputs;
        if inputs.grasps.len() != 1 {
            let selection = request.runs.selection()?;
            return Err(BadInput(format!(
                "--grasps {selection}: simulate runs one grasp, this names {} (pick one: {}:ID)",
                inputs.grasps.len(),
                crate::planning::GraspSelection { ids: None, ..selection.clone() }
            ))
            .into());
        }
        inputs.check_simulation(SimOptions::default().world.dt)?;
        Ok(Simulation { base })
    }
    fn prepared(&self) -> &Prepared<SimulateRequest> {
        &self.base
    }
    fn unit_count(&self) -> usize {
        1
    }
    fn folders(&self) -> Vec<&'static str> {
        self.base.request.outputs.folders()
    }
    fn progress(&self, _: usize) -> (u64, &'static str) {
        // One run: no bar worth drawing.
        (0, "simulate")
    }
    fn stopped(&self, _: Option<Shard>) -> String {
        "simulate interrupted: nothing was written".into()
    }
    fn evaluate(&self, _: &[usize], out: &Path, _: &(dyn Fn() + Sync)) -> StudyResult<Vec<(RunResult, Simulated)>> {
        let (task, grasp) = (&self.base.inputs.tasks[0], &self.base.inputs.grasps[0]);
        let analytic = evaluate_run(&self.base.inputs.setup, task, grasp)?;
        let simulated = simulate_all(&self.base.inputs, &[0], &[&analytic], out, &self.base.request.outputs, &|| {})?;
        Ok(simulated.into_iter().map(|s| (analytic.clone(), s)).collect())
    }
    fn finish(&self, results: Vec<(RunResult, Simulated)>, out: &Path, console: &Console) -> StudyResult<Self::Output> {
        let (analytic, simulated) =
            results.into_iter().next().ok_or_else(|| Failure::Internal("simulate: no run".into()))?;
        // Interrupted is what the run says, not the signal: a signal after the run
        // has finished leaves its complete outputs and exit code 0.
        if analytic.status == RunStatus::Interrupted || simulated.summary.status == SimStatus::Interrupted {
            return Err(Interrupted(self.stopped(None)).into());
        }
        let mut simulated = [simulated];
        simulated[0].summary.compare_grip(analytic.metrics.as_ref().and_then(|m| m.grip_margin));
        write_layout(&self.base.inputs, &simulated, out)?;
        let [simulated] = simulated;
        let stem = self.base.inputs.stem(&self.base.inputs.tasks[0].name, &self.base.inputs.grasps[0]);
        let mut text = markdown::sim_comparison_table(std::slice::from_ref(&simulated.summary));
        if let Some(a) = crate::sim::GripAgreement::of([(simulated.summary.grip_margin, &simulated.summary)]) {
            text.push_str(&markdown::grip_agreement_line(&a));
            text.push('\n');
        }
        // A grasp the hand cannot take has no steps, so nothing of its own was written.
        if simulated.step_logged {
            text.push_str(&format!("wrote {}\n", out.join("sim").join(format!("{stem}.csv")).display()));
        }
        if simulated.recorded {
            text.push_str(&format!("wrote {}\n", out.join(format!("{stem}.mcap")).display()));
        }
        console.say(&text);
        Ok((simulated.summary, stem))
    }
}

/// Simulate the (task, grasp) pairs `selected` (indices into
/// [`Inputs::pairs`]) in parallel, writing each run's files as it finishes;
/// `analytic[i]` is the analytic run of `selected[i]` (for the recording).
pub(crate) fn simulate_all(
    inputs: &Inputs,
    selected: &[usize],
    analytic: &[&RunResult],
    out: &Path,
    outputs: &SimOutputs,
    progress: &(dyn Fn() + Sync),
) -> StudyResult<Vec<Simulated>> {
    let joints = inputs.setup.chain.joint_names();
    let visuals = if outputs.record { Some(inputs.visuals(&outputs.mesh_path)) } else { None };
    let setup = &inputs.setup;
    let pairs = inputs.pairs();
    // With a hand in the scene, grasps it cannot take are not simulated (as pareto rejects them).
    let clearance = setup.scene.has_gripper.then(|| TableClearance::new(setup));
    selected
        .par_iter()
        .enumerate()
        .map(|(i, &unit)| -> StudyResult<Simulated> {
            let (t, g) = pairs[unit];
            let (task, grasp) = (&inputs.tasks[t], &inputs.grasps[g]);
            let r = simulate_feasible(setup, clearance.as_ref(), task, grasp, &SimOptions::default())?;
            let stem = inputs.stem(&task.name, grasp);
            // A grasp the hand cannot take (or a run interrupted before its first step) has no steps.
            let stepped = !r.log.is_empty();
            if stepped {
                if outputs.step_logs {
                    write_atomic(&out.join("sim").join(format!("{stem}.csv")), |w| csv::sim_steps(w, &joints, &r))?;
                }
                if let Some(visuals) = visuals {
                    let rec = RecordingInputs::of(setup, task, Some(analytic[i]), visuals);
                    write_recording(&out.join(format!("{stem}.mcap")), &rec, &r)?;
                }
            }
            progress();
            let trace = (r.summary.status == SimStatus::Ok && stepped).then(|| r.torque_trace(10));
            Ok(Simulated {
                summary: r.summary,
                trace,
                recorded: outputs.record && stepped,
                step_logged: outputs.step_logs && stepped,
            })
        })
        .collect()
}

/// The Foxglove layout for the robot's joints, beside its recordings, when any was written.
pub(crate) fn write_layout(inputs: &Inputs, simulated: &[Simulated], out: &Path) -> StudyResult<()> {
    if simulated.iter().any(|s| s.recorded) {
        let setup = &inputs.setup;
        let path = out.join(crate::record::layout_file(&setup.tree, &setup.chain, setup.scene.arm.as_deref()));
        let layout = crate::record::layout_json(&setup.tree, &setup.chain);
        // A robot of the same URDF name with other joints and no label (or an older postgrasp) wrote another layout here.
        if std::fs::read(&path).is_ok_and(|old| old != layout.as_bytes()) {
            eprintln!(
                "postgrasp: warning: {} held another layout (of another robot named '{}', or from an older postgrasp); replaced: scenes of robots that share a URDF name keep their layouts apart by `[robot] arm` labels",
                path.display(),
                setup.tree.name
            );
        }
        write_bytes(&path, layout.as_bytes())?;
    }
    Ok(())
}

/// The run the torque figure shows: the first task's middle grasp if it ended
/// ok, else the first run that did.
fn showcase(simulated: &[Simulated], grasps: usize) -> Option<&TorqueTrace> {
    let traces = || simulated.iter().filter_map(|s| s.trace.as_ref());
    simulated.get(grasps / 2).and_then(|s| s.trace.as_ref()).or_else(|| traces().next())
}

/// `report/sim_summary.csv|json`, the torque figure, and the simulation section of report.md.
pub(crate) fn write_simulation_report(inputs: &Inputs, simulated: &[Simulated], out: &Path) -> StudyResult<String> {
    let joints = inputs.setup.chain.joint_names();
    let report = out.join("report");
    let summaries: Vec<SimSummary> = simulated.iter().map(|s| s.summary.clone()).collect();
    write_atomic(&report.join("sim_summary.csv"), |w| csv::sim_summary(w, &summaries, &joints))?;
    write_bytes(&report.join("sim_summary.json"), pretty(&summaries)?.as_bytes())?;
    let mut figure = None;
    if let Some(tr) = showcase(simulated, inputs.grasps.len()) {
        let title = format!("{} grasp {}: applied torque (simulation) vs analytic feed-forward", tr.task, tr.grasp);
        let fig = drawn(
            "the torque comparison",
            plots::torque_comparison(&title, &joints, &tr.t, &tr.applied, &tr.analytic),
        )?;
        let stem = format!("sim_torques_{}", inputs.stem_of(&tr.task, tr.grasp));
        write_figure(&report, &stem, &fig)?;
        figure = Some((title, stem));
    }
    Ok(markdown::simulation_report(inputs, &summaries, figure.as_ref().map(|(t, s)| (t.as_str(), s.as_str()))))
}
