//! `postgrasp simulate`: one (task, grasp) in the rapier world, compared with
//! the analytic core; its recording and, with `--step-logs`, its per-step CSV.

use std::path::PathBuf;

use crate::commands::sweep::{simulate_all, split, write_layout, SimOutputs};
use crate::error::Interrupted;
use crate::export::markdown;
use crate::output::prepare_out_dir;
use crate::pipeline::{evaluate_run, InputSpec, Inputs};
use crate::planning::Limits;
use crate::sim::SimOptions;

/// What `simulate` runs and where it writes.
#[derive(Clone, Debug)]
pub struct SimulateOptions {
    /// Scene file (`None`: the embedded paper scene).
    pub scene: Option<PathBuf>,
    /// Task file.
    pub task: PathBuf,
    /// The one grasp to simulate.
    pub grasps: crate::planning::GraspSelection,
    /// Output directory.
    pub out: PathBuf,
    /// Write the MCAP recording.
    pub record: bool,
    /// Write the per-step CSV.
    pub step_logs: bool,
    /// Override of the scene's grasp model.
    pub grasp_model: Option<crate::planning::GraspModel>,
    /// Bounds on the sizes the inputs imply.
    pub limits: Limits,
}

/// Run `simulate`.
pub fn run(opts: &SimulateOptions) -> anyhow::Result<()> {
    let (summary, stem) = simulate_one(opts)?;
    print!("{}", markdown::sim_comparison_table(std::slice::from_ref(&summary)));
    if opts.step_logs {
        println!("wrote {}", opts.out.join("sim").join(format!("{stem}.csv")).display());
    }
    if opts.record {
        println!("wrote {}", opts.out.join(format!("{stem}.mcap")).display());
    }
    Ok(())
}

/// Simulate the one grasp `opts` names and write its outputs (the layout, and
/// the recording and step log if asked); its summary and its files' stem.
pub fn simulate_one(opts: &SimulateOptions) -> anyhow::Result<(crate::sim::SimSummary, String)> {
    let spec = InputSpec {
        scene: opts.scene.clone(),
        tasks: vec![opts.task.clone()],
        grasps: opts.grasps.clone(),
        gravity: None,
        grasp_model: opts.grasp_model,
        limits: opts.limits,
    };
    let inputs = Inputs::load(&spec)?;
    if inputs.grasps.len() != 1 {
        anyhow::bail!(crate::error::BadInput(format!(
            "--grasps {}: simulate runs one grasp, this names {} (pick one: {}:ID)",
            opts.grasps,
            inputs.grasps.len(),
            crate::planning::GraspSelection { ids: None, ..opts.grasps.clone() }
        )));
    }
    inputs.check_simulation(SimOptions::default().world.dt)?;
    let subs: &[&str] = if opts.step_logs { &["sim"] } else { &[] };
    let _lock = prepare_out_dir(&opts.out, subs)?;
    let (task, grasp) = (&inputs.tasks[0], &inputs.grasps[0]);
    let analytic = evaluate_run(&inputs.setup, task, grasp)?;
    let outputs = SimOutputs { record: opts.record, step_logs: opts.step_logs };
    let simulated = simulate_all(&inputs, &[0], &[&analytic], &opts.out, outputs, &|| {})?;
    crate::pipeline::interrupt::test_point("runs_done");
    // Interrupted is what the run says, not the signal: a signal after the run
    // has finished leaves its complete outputs and exit code 0.
    let (summaries, _) = split(simulated.clone());
    if analytic.status == crate::pipeline::RunStatus::Interrupted
        || summaries.iter().any(|s| s.status == crate::sim::SimStatus::Interrupted)
    {
        anyhow::bail!(Interrupted("simulate interrupted: nothing was written".into()));
    }
    write_layout(&inputs, &simulated, &opts.out)?;
    let stem = inputs.stem(&task.name, grasp);
    let summary = summaries.into_iter().next().ok_or_else(|| anyhow::anyhow!("simulate: no run"))?;
    Ok((summary, stem))
}
