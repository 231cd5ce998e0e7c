//! `postgrasp simulate` (one run) and `postgrasp sweep` (every run: the paper
//! pipeline and its simulation), with per-step logs and the comparison report.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::commands::dynamics::BadInput;
use crate::commands::evaluate::{
    evaluate_all, load_inputs, prepare_out_dir, progress_bar, tables, write_outputs, Inputs, Norm,
};
use crate::model::quaternion_w_positive;
use crate::report::{fmt_f64, plots, write_atomic};
use crate::simulation::{simulate_run, SimOptions, SimResult, SimSummary};

#[derive(Clone, Debug)]
pub struct SimulateArgs {
    pub scene: Option<PathBuf>,
    pub task: PathBuf,
    pub grasp: usize,
    pub out: PathBuf,
    pub record: bool,
}

#[derive(Clone, Debug)]
pub struct SweepArgs {
    pub scene: Option<PathBuf>,
    pub tasks: Vec<PathBuf>,
    pub grasps: Option<Vec<usize>>,
    pub gravity: Option<bool>,
    pub out: PathBuf,
    pub quiet: bool,
    pub record: bool,
}

fn sim_csv(w: &mut dyn Write, joints: &[&str], r: &SimResult) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let mut head: Vec<String> = vec!["t".into(), "phase".into(), "attached".into()];
    for p in ["q_", "v_", "q_ref_", "v_ref_", "a_ref_", "tau_", "tau_ff_"] {
        head.extend(joints.iter().map(|j| format!("{p}{j}")));
    }
    head.extend(["obj_x", "obj_y", "obj_z", "obj_qx", "obj_qy", "obj_qz", "obj_qw"].map(String::from));
    wr.write_record(&head)?;
    for s in &r.log {
        let mut row = vec![fmt_f64(s.t), r.phases[s.phase].clone(), u8::from(s.attached).to_string()];
        for v in [&s.q, &s.v, &s.q_ref, &s.v_ref, &s.a_ref, &s.tau, &s.tau_ff] {
            row.extend(v.iter().map(|x| fmt_f64(*x)));
        }
        let t = s.base_from_object.translation.vector;
        let q = quaternion_w_positive(&s.base_from_object);
        row.extend([t.x, t.y, t.z, q.i, q.j, q.k, q.w].map(fmt_f64));
        wr.write_record(&row)?;
    }
    wr.flush()
}

/// One line per run for the terminal and report.md.
fn comparison_table(summaries: &[SimSummary]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>6} {:>5} {:>10} {:>10} {:>10} {:>10} {:>11} {:>6} {:>10}  status",
        "task", "grasp", "track", "obj err", "placed", "max |Δτ|", "rel RMS Δτ", "sat", "replay"
    );
    for r in summaries {
        let max_dtau = r.max_tau_diff.iter().copied().fold(0.0, f64::max);
        let rel = r.rel_rms_tau_diff.iter().copied().fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "{:>6} {:>5} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>11.2e} {:>6} {:>10.2e}  {}",
            r.task,
            r.grasp,
            r.max_tracking_error,
            r.max_object_error,
            r.final_object_error,
            max_dtau,
            rel,
            r.saturation_steps,
            r.replay_max,
            status_line(r)
        );
    }
    s
}

fn status_line(r: &SimSummary) -> String {
    use crate::simulation::SimStatus as S;
    match &r.status {
        S::Ok => "ok".into(),
        S::IkFailed { phase, waypoint, position_error, .. } => {
            format!("ik_failed in {phase} at waypoint {waypoint} ({position_error:.2e} m)")
        }
        S::Saturated { steps, first_time, joint } => {
            format!("saturated: {steps} steps, first {joint} at t = {first_time:.3} s")
        }
        S::Diverged { time, joint, error } => format!("diverged: {joint} off by {error:.3} rad at t = {time:.3} s"),
        S::Misplaced { error } => format!("misplaced by {error:.4} m"),
        S::Interrupted => "interrupted (nothing written)".into(),
    }
}

fn sim_summary_csv(w: &mut dyn Write, summaries: &[SimSummary], joints: &[&str]) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let mut head: Vec<String> = [
        "task",
        "grasp",
        "status",
        "detail",
        "steps",
        "max_tracking_error",
        "max_object_error",
        "final_object_error",
        "saturation_steps",
        "replay_max",
        "replay_rms",
    ]
    .map(String::from)
    .to_vec();
    for p in ["rms_tau_diff_", "max_tau_diff_", "rel_rms_tau_diff_"] {
        head.extend(joints.iter().map(|j| format!("{p}{j}")));
    }
    wr.write_record(&head)?;
    for r in summaries {
        let mut row = vec![
            r.task.clone(),
            r.grasp.to_string(),
            r.status.label().to_string(),
            status_line(r),
            r.steps.to_string(),
        ];
        row.extend([r.max_tracking_error, r.max_object_error, r.final_object_error].map(fmt_f64));
        row.push(r.saturation_steps.to_string());
        row.extend([r.replay_max, r.replay_rms].map(fmt_f64));
        for v in [&r.rms_tau_diff, &r.max_tau_diff, &r.rel_rms_tau_diff] {
            // Runs that never ran (interrupted, ik_failed) have no per-joint values.
            row.extend((0..joints.len()).map(|i| v.get(i).map_or(String::new(), |x| fmt_f64(*x))));
        }
        wr.write_record(&row)?;
    }
    wr.flush()
}

/// Simulate every (task, grasp) in parallel, writing each log as it finishes;
/// returns the summaries in input order.
fn simulate_all(
    inputs: &Inputs,
    out: &Path,
    record: bool,
    progress: &indicatif::ProgressBar,
) -> anyhow::Result<Vec<SimSummary>> {
    let joints = inputs.setup.chain.joint_names();
    let pairs: Vec<(usize, usize)> =
        (0..inputs.tasks.len()).flat_map(|t| (0..inputs.grasps.len()).map(move |g| (t, g))).collect();
    pairs
        .par_iter()
        .map(|&(t, g)| -> anyhow::Result<SimSummary> {
            let task = &inputs.tasks[t];
            let grasp = &inputs.grasps[g];
            let r = simulate_run(&inputs.setup, task, grasp, &SimOptions::default())?;
            if !r.log.is_empty() {
                let path = out.join("sim").join(format!("{}_g{:02}.csv", task.name, grasp.number));
                write_atomic(&path, |w| sim_csv(w, &joints, &r))?;
                if record {
                    let analytic = crate::trial::evaluate_run(&inputs.setup, task, grasp)?;
                    let timing = &inputs.setup.scene.timing;
                    let rec = crate::record::RecordingInputs {
                        tree: &inputs.setup.tree,
                        chain: &inputs.setup.chain,
                        task,
                        scene_text: &inputs.setup.scene.source_text,
                        scene_source: &inputs.setup.scene.source,
                        table_size: inputs.setup.scene.table.size,
                        table_position: inputs.setup.scene.table.position,
                        object_size: inputs.setup.scene.object.size,
                        analytic: Some(&analytic),
                        task_start: timing.approach + timing.descend + timing.hold,
                    };
                    crate::record::write_recording(
                        &out.join(format!("{}_g{:02}.mcap", task.name, grasp.number)),
                        &rec,
                        &r,
                    )?;
                }
            }
            progress.inc(1);
            Ok(r.summary)
        })
        .collect()
}

/// The run the torque figure shows: the first task's middle grasp if it ended ok,
/// else the first run that did (re-simulated for its log: runs are deterministic).
fn showcase(inputs: &Inputs, summaries: &[SimSummary]) -> anyhow::Result<Option<SimResult>> {
    let ng = inputs.grasps.len();
    let ok = |i: usize| summaries.get(i).is_some_and(|s| s.status == crate::simulation::SimStatus::Ok);
    let Some(i) = (if ok(ng / 2) { Some(ng / 2) } else { (0..summaries.len()).find(|&i| ok(i)) }) else {
        return Ok(None);
    };
    let (t, g) = (i / ng, i % ng);
    let r = simulate_run(&inputs.setup, &inputs.tasks[t], &inputs.grasps[g], &SimOptions::default())?;
    // Interrupted meanwhile: no figure rather than an empty one.
    Ok((r.summary.status == crate::simulation::SimStatus::Ok && !r.log.is_empty()).then_some(r))
}

fn write_sim_report(
    inputs: &Inputs,
    summaries: &[SimSummary],
    showcase: Option<&SimResult>,
    out: &Path,
) -> anyhow::Result<String> {
    let joints = inputs.setup.chain.joint_names();
    let report = out.join("report");
    write_atomic(&report.join("sim_summary.csv"), |w| sim_summary_csv(w, summaries, &joints))?;
    let json = serde_json::to_string_pretty(summaries)? + "\n";
    write_atomic(&report.join("sim_summary.json"), |w| w.write_all(json.as_bytes()))?;
    let mut md = String::new();
    let _ = writeln!(md, "\n## Simulation versus the analytic core\n");
    let _ = writeln!(md, "rapier3d-f64 multibody, dt = {} s, computed torque (kp = {}, kd = {}), torque limits from the URDF. `track`: max joint tracking error (rad); `obj err`: max distance of the object from its planned path during the task (m); `placed`: final distance from the place target (m); `Δτ` = applied − analytic feed-forward `RNEA(q_ref, v_ref, a_ref)` (N·m; relative RMS per joint, largest joint shown); `replay`: max |RNEA(q_k, v_k, (v_{{k+1}} − v_k)/dt) − τ_k| from the simulator's own states (N·m).\n", summaries.first().map_or(1e-3, |s| s.dt), inputs.setup.scene.controller.kp, inputs.setup.scene.controller.kd);
    let _ = writeln!(md, "```text\n{}```\n", comparison_table(summaries));
    if let Some(r) = showcase {
        let stride = 10;
        let t: Vec<f64> = r.log.iter().step_by(stride).map(|s| s.t).collect();
        let applied: Vec<Vec<f64>> =
            (0..joints.len()).map(|i| r.log.iter().step_by(stride).map(|s| s.tau[i]).collect()).collect();
        let analytic: Vec<Vec<f64>> =
            (0..joints.len()).map(|i| r.log.iter().step_by(stride).map(|s| s.tau_ff[i]).collect()).collect();
        let title = format!(
            "{} grasp {}: applied torque (simulation) vs analytic feed-forward",
            r.summary.task, r.summary.grasp
        );
        let fig = plots::torque_comparison(&title, &joints, &t, &applied, &analytic)
            .map_err(|e| anyhow::anyhow!("drawing the torque comparison: {e}"))?;
        let stem = format!("sim_torques_{}_g{:02}", r.summary.task, r.summary.grasp);
        write_atomic(&report.join(format!("{stem}.svg")), |w| w.write_all(fig.svg.as_bytes()))?;
        write_atomic(&report.join(format!("{stem}.png")), |w| w.write_all(&fig.png))?;
        let _ = writeln!(md, "![{title}]({stem}.png)");
    }
    Ok(md)
}

pub fn run_simulate(args: &SimulateArgs) -> anyhow::Result<()> {
    let inputs = load_inputs(args.scene.as_deref(), std::slice::from_ref(&args.task), Some(&[args.grasp]), None)?;
    prepare_out_dir(&args.out)?;
    std::fs::create_dir_all(args.out.join("sim"))
        .map_err(|e| BadInput(format!("cannot create {}: {e}", args.out.join("sim").display())))?;
    let pb = progress_bar(1, true, "");
    let summaries = simulate_all(&inputs, &args.out, args.record, &pb)?;
    print!("{}", comparison_table(&summaries));
    println!(
        "wrote {}",
        args.out.join("sim").join(format!("{}_g{:02}.csv", inputs.tasks[0].name, args.grasp)).display()
    );
    Ok(())
}

pub fn run_sweep(args: &SweepArgs) -> anyhow::Result<()> {
    let inputs = load_inputs(args.scene.as_deref(), &args.tasks, args.grasps.as_deref(), args.gravity)?;
    prepare_out_dir(&args.out)?;
    std::fs::create_dir_all(args.out.join("sim"))
        .map_err(|e| BadInput(format!("cannot create {}: {e}", args.out.join("sim").display())))?;
    let n = (inputs.tasks.len() * inputs.grasps.len()) as u64;
    let pb = progress_bar(2 * n, args.quiet, "sweep");
    let outcomes = evaluate_all(&inputs, Norm::Integral, &pb)?;
    let summaries = simulate_all(&inputs, &args.out, args.record, &pb)?;
    pb.finish_and_clear();
    let showcase = showcase(&inputs, &summaries)?;
    write_outputs(&inputs, &outcomes, Norm::Integral, &args.out)?;
    let md = write_sim_report(&inputs, &summaries, showcase.as_ref(), &args.out)?;
    let report = args.out.join("report").join("report.md");
    let mut text = std::fs::read_to_string(&report).unwrap_or_default();
    text.push_str(&md);
    write_atomic(&report, |w| w.write_all(text.as_bytes()))?;
    if !args.quiet {
        print!("{}", tables(&inputs, &outcomes, Norm::Integral));
        println!("\nsimulation (rapier3d-f64, dt = 1 ms, computed torque):");
        print!("{}", comparison_table(&summaries));
        let mut counts = std::collections::BTreeMap::new();
        for s in &summaries {
            *counts.entry(s.status.label()).or_insert(0) += 1;
        }
        let c: Vec<String> = counts.iter().map(|(k, v)| format!("{v} {k}")).collect();
        println!("{} simulated runs: {}", summaries.len(), c.join(", "));
        println!("wrote {}", report.display());
    }
    if crate::interrupt::requested() {
        let done = summaries.iter().filter(|s| s.status != crate::simulation::SimStatus::Interrupted).count();
        anyhow::bail!(Interrupted(format!(
            "sweep interrupted: {done} of {} simulated runs finished and were written; the summaries in {} list every run's status",
            summaries.len(),
            args.out.join("report").display()
        )));
    }
    Ok(())
}

/// The sweep stopped on Ctrl-C (exit code 130).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);
