//! `postgrasp evaluate`: the paper pipeline for every (task, grasp), with the
//! per-task comparison, waypoint CSVs, a JSON/CSV summary, report.md and figures.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use rayon::prelude::*;
use serde::Serialize;

use crate::commands::dynamics::BadInput;
use crate::metrics::selection::{select, Objectives, Selection};
use crate::model::quaternion_w_positive;
use crate::planning::{Grasp, Scene, Task};
use crate::report::{fmt_f64, plots, write_atomic};
use crate::trial::{evaluate_run, RunResult, Setup};

/// Which scalar of a metric the comparison uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Norm {
    /// `∫ f ds` (the paper's equations).
    Integral,
    /// `sqrt(∫ f² ds)` (the paper's figure caption).
    L2,
}

#[derive(Clone, Debug)]
pub struct EvaluateArgs {
    pub scene: Option<PathBuf>,
    pub tasks: Vec<PathBuf>,
    pub grasps: Option<Vec<usize>>,
    pub gravity: Option<bool>,
    pub out: PathBuf,
    pub norm: Norm,
    pub quiet: bool,
    pub json: bool,
}

/// The loaded inputs of a sweep.
pub struct Inputs {
    pub setup: Setup,
    pub tasks: Vec<Task>,
    pub grasps: Vec<Grasp>,
}

pub fn load_inputs(
    scene: Option<&Path>,
    tasks: &[PathBuf],
    grasps: Option<&[usize]>,
    gravity: Option<bool>,
) -> anyhow::Result<Inputs> {
    let scene = match scene {
        Some(p) => Scene::from_file(p)?,
        None => Scene::from_toml(crate::defaults::PAPER_SCENE, crate::defaults::PAPER_SCENE_SOURCE, None)?,
    };
    let setup = Setup::new(scene, gravity)?;
    let tasks: Vec<Task> = if tasks.is_empty() {
        crate::defaults::PAPER_TASKS
            .iter()
            .map(|(name, text)| Task::from_toml(text, name, &format!("<embedded tasks/{name}.toml>")))
            .collect::<Result<_, _>>()?
    } else {
        tasks.iter().map(|p| Task::from_file(p)).collect::<Result<_, _>>()?
    };
    let mut names: Vec<&str> = tasks.iter().map(|t| t.name.as_str()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        anyhow::bail!(BadInput(format!("two tasks are named '{}': their outputs would overwrite each other", w[0])));
    }
    let all = &setup.scene.grasps;
    let grasps = match grasps {
        None => all.clone(),
        Some(list) => {
            let mut out = Vec::new();
            for &n in list {
                let g = all.iter().find(|g| g.number == n).ok_or_else(|| {
                    BadInput(format!(
                        "--grasps: there is no grasp {n}; the scene {} defines grasps 1..{}",
                        setup.scene.source,
                        all.len()
                    ))
                })?;
                if !out.iter().any(|x: &Grasp| x.number == n) {
                    out.push(g.clone());
                }
            }
            out
        }
    };
    Ok(Inputs { setup, tasks, grasps })
}

/// Runs of one task and the comparison across its grasps.
pub struct TaskOutcome<'a> {
    pub task: &'a Task,
    pub runs: Vec<RunResult>,
    pub selection: Selection,
}

fn objectives(r: &RunResult, norm: Norm) -> Option<Objectives> {
    if r.status != crate::trial::RunStatus::Ok {
        return None;
    }
    r.metrics.as_ref().map(|m| match norm {
        Norm::Integral => [m.h_tov, m.h_tme, m.h_tem],
        Norm::L2 => [m.l2_tov, m.l2_tme, m.l2_tem],
    })
}

/// Evaluate every (task, grasp) in parallel; results in input order.
pub fn evaluate_all<'a>(
    inputs: &'a Inputs,
    norm: Norm,
    progress: &indicatif::ProgressBar,
) -> anyhow::Result<Vec<TaskOutcome<'a>>> {
    let pairs: Vec<(usize, &Grasp)> =
        (0..inputs.tasks.len()).flat_map(|t| inputs.grasps.iter().map(move |g| (t, g))).collect();
    let results: Vec<RunResult> = pairs
        .par_iter()
        .map(|&(t, g)| {
            let r = evaluate_run(&inputs.setup, &inputs.tasks[t], g);
            progress.inc(1);
            r
        })
        .collect::<Result<_, _>>()?;
    let mut it = results.into_iter();
    let mut out = Vec::new();
    for task in &inputs.tasks {
        let runs: Vec<RunResult> = it.by_ref().take(inputs.grasps.len()).collect();
        let numbers: Vec<usize> = runs.iter().map(|r| r.grasp).collect();
        let values: Vec<Option<Objectives>> = runs.iter().map(|r| objectives(r, norm)).collect();
        let selection = select(&numbers, &values);
        out.push(TaskOutcome { task, runs, selection });
    }
    Ok(out)
}

/// Check the output directory is usable before any work: create it and write a probe.
pub fn prepare_out_dir(out: &Path) -> Result<(), BadInput> {
    for sub in ["waypoints", "report"] {
        std::fs::create_dir_all(out.join(sub))
            .map_err(|e| BadInput(format!("cannot create output directory {}: {e}", out.join(sub).display())))?;
    }
    let probe = out.join("report").join(".postgrasp-write-test");
    std::fs::write(&probe, b"")
        .map_err(|e| BadInput(format!("output directory {} is not writable: {e}", out.display())))?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

pub fn run(args: &EvaluateArgs) -> anyhow::Result<()> {
    let inputs = load_inputs(args.scene.as_deref(), &args.tasks, args.grasps.as_deref(), args.gravity)?;
    prepare_out_dir(&args.out)?;
    let total = (inputs.tasks.len() * inputs.grasps.len()) as u64;
    let progress = progress_bar(total, args.quiet || args.json, "evaluating");
    let outcomes = evaluate_all(&inputs, args.norm, &progress)?;
    progress.finish_and_clear();
    write_outputs(&inputs, &outcomes, args.norm, &args.out)?;
    let mut stdout = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut stdout, &summary(&inputs, &outcomes, args.norm))?;
        writeln!(stdout)?;
    } else if !args.quiet {
        write!(stdout, "{}", tables(&inputs, &outcomes, args.norm))?;
        writeln!(stdout, "wrote {}", args.out.join("report").join("report.md").display())?;
    }
    Ok(())
}

pub fn progress_bar(total: u64, hidden: bool, what: &str) -> indicatif::ProgressBar {
    if hidden {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(total);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} runs ({elapsed})") {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message(what.to_string());
    pb
}

fn setting(inputs: &Inputs, norm: Norm) -> String {
    format!(
        "gravity {}, {} of each metric",
        if inputs.setup.gravity { "on" } else { "off" },
        match norm {
            Norm::Integral => "integral",
            Norm::L2 => "L2 norm",
        }
    )
}

/// The per-task tables printed to the terminal (and embedded in report.md).
pub fn tables(inputs: &Inputs, outcomes: &[TaskOutcome], norm: Norm) -> String {
    let mut s = String::new();
    for o in outcomes {
        let _ = writeln!(s, "\n{}: {} ({})", o.task.name, o.task.description, setting(inputs, norm));
        let _ = writeln!(
            s,
            "{:>5} {:>11} {:>12} {:>10} {:>8} {:>8} {:>8} {:>8} {:>8}  status",
            "grasp", "H_TOV", "H_TME", "H_TEM", "TOV/max", "TME/max", "TEM/max", "margin", "τ/limit"
        );
        for (r, n) in o.runs.iter().zip(&o.selection.normalised) {
            match (&r.metrics, n) {
                (Some(m), Some(n)) => {
                    let v = match norm {
                        Norm::Integral => [m.h_tov, m.h_tme, m.h_tem],
                        Norm::L2 => [m.l2_tov, m.l2_tme, m.l2_tem],
                    };
                    let peak = m.peak_torque_fraction.iter().copied().fold(0.0, f64::max);
                    let _ = writeln!(
                        s,
                        "{:>5} {:>11.6} {:>12.4} {:>10.5} {:>8.4} {:>8.4} {:>8.4} {:>8.3} {:>8.3}  {}",
                        r.grasp,
                        v[0],
                        v[1],
                        v[2],
                        n[0],
                        n[1],
                        n[2],
                        m.min_limit_margin,
                        peak,
                        r.status.label()
                    );
                }
                _ => {
                    let _ = writeln!(
                        s,
                        "{:>5} {:>11} {:>12} {:>10} {:>8} {:>8} {:>8} {:>8} {:>8}  {}",
                        r.grasp,
                        "-",
                        "-",
                        "-",
                        "-",
                        "-",
                        "-",
                        "-",
                        "-",
                        r.status.describe()
                    );
                }
            }
        }
        let b = |x: Option<usize>| x.map_or("-".to_string(), |g| g.to_string());
        let _ = writeln!(
            s,
            "best: TOV grasp {}, effort grasp {}, effective mass grasp {}; {}",
            b(o.selection.best_tov),
            b(o.selection.best_tme),
            b(o.selection.best_tem),
            o.selection.verdict
        );
    }
    s
}

#[derive(Serialize)]
struct RunSummary<'a> {
    task: &'a str,
    grasp: usize,
    #[serde(flatten)]
    status: &'a crate::trial::RunStatus,
    metrics: Option<&'a crate::trial::RunMetrics>,
    normalised: Option<NormalisedSummary>,
    peak_torque_fraction_by_joint: Vec<(String, f64)>,
}

#[derive(Serialize)]
struct NormalisedSummary {
    tov: f64,
    tme: f64,
    tem: f64,
}

#[derive(Serialize)]
struct TaskSummary<'a> {
    task: &'a str,
    description: &'a str,
    duration: f64,
    sample_rate: f64,
    segments: Vec<SegmentSummary<'a>>,
    /// The task file exactly as read.
    task_toml: &'a str,
    best_tov: Option<usize>,
    best_tme: Option<usize>,
    best_tem: Option<usize>,
    conflict: bool,
    verdict: &'a str,
}

#[derive(Serialize)]
struct SegmentSummary<'a> {
    name: &'a str,
    translation: [f64; 3],
    duration: f64,
    time_law: crate::planning::TimeLaw,
}

#[derive(Serialize)]
struct GraspSummary {
    number: usize,
    position_in_object: [f64; 3],
    quaternion_in_object: [f64; 4],
}

#[derive(Serialize)]
struct Summary<'a> {
    postgrasp_version: &'a str,
    /// True when Ctrl-C stopped the sweep: runs with status `interrupted` did not run.
    interrupted: bool,
    scene: &'a str,
    scene_description: &'a str,
    gravity: bool,
    comparison: Norm,
    object_mass: f64,
    object_size: [f64; 3],
    object_position: [f64; 3],
    start: Vec<(String, f64)>,
    grasps: Vec<GraspSummary>,
    /// The scene file exactly as read (every parameter used, IK and controller settings included).
    scene_toml: &'a str,
    tasks: Vec<TaskSummary<'a>>,
    runs: Vec<RunSummary<'a>>,
    status_counts: std::collections::BTreeMap<&'static str, usize>,
}

fn summary<'a>(inputs: &'a Inputs, outcomes: &'a [TaskOutcome], norm: Norm) -> Summary<'a> {
    let s = &inputs.setup.scene;
    let joints = inputs.setup.chain.joint_names();
    let mut counts = std::collections::BTreeMap::new();
    let mut runs = Vec::new();
    for o in outcomes {
        for (r, n) in o.runs.iter().zip(&o.selection.normalised) {
            *counts.entry(r.status.label()).or_insert(0) += 1;
            runs.push(RunSummary {
                task: &o.task.name,
                grasp: r.grasp,
                status: &r.status,
                metrics: r.metrics.as_ref(),
                normalised: n.map(|n| NormalisedSummary { tov: n[0], tme: n[1], tem: n[2] }),
                peak_torque_fraction_by_joint: r
                    .metrics
                    .as_ref()
                    .map(|m| joints.iter().map(|j| j.to_string()).zip(m.peak_torque_fraction.iter().copied()).collect())
                    .unwrap_or_default(),
            });
        }
    }
    Summary {
        postgrasp_version: env!("CARGO_PKG_VERSION"),
        interrupted: crate::interrupt::requested(),
        scene: &s.source,
        scene_description: &s.description,
        gravity: inputs.setup.gravity,
        comparison: norm,
        object_mass: s.object.mass,
        object_size: s.object.size.into(),
        object_position: s.object.base_from_object.translation.vector.into(),
        start: inputs
            .setup
            .chain
            .joint_names()
            .iter()
            .map(|j| j.to_string())
            .zip(inputs.setup.q_start.iter().copied())
            .collect(),
        grasps: inputs
            .grasps
            .iter()
            .map(|g| {
                let q = quaternion_w_positive(&g.object_from_grasp);
                GraspSummary {
                    number: g.number,
                    position_in_object: g.object_from_grasp.translation.vector.into(),
                    quaternion_in_object: [q.i, q.j, q.k, q.w],
                }
            })
            .collect(),
        scene_toml: &s.source_text,
        tasks: outcomes
            .iter()
            .map(|o| TaskSummary {
                task: &o.task.name,
                description: &o.task.description,
                duration: o.task.duration(),
                sample_rate: o.task.sample_rate,
                task_toml: &o.task.source_text,
                segments: o
                    .task
                    .segments
                    .iter()
                    .map(|g| SegmentSummary {
                        name: &g.name,
                        translation: g.translation.into(),
                        duration: g.duration,
                        time_law: g.time_law,
                    })
                    .collect(),
                best_tov: o.selection.best_tov,
                best_tme: o.selection.best_tme,
                best_tem: o.selection.best_tem,
                conflict: o.selection.conflict,
                verdict: &o.selection.verdict,
            })
            .collect(),
        runs,
        status_counts: counts,
    }
}

fn waypoint_csv(w: &mut dyn Write, joints: &[&str], r: &RunResult) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let mut head: Vec<String> = vec!["t".into(), "s".into(), "phase".into()];
    for p in ["q_", "v_", "a_", "tau_"] {
        head.extend(joints.iter().map(|j| format!("{p}{j}")));
    }
    head.extend(
        ["x", "y", "z", "qx", "qy", "qz", "qw", "obj_x", "obj_y", "obj_z", "obj_qx", "obj_qy", "obj_qz", "obj_qw"]
            .map(String::from),
    );
    head.extend(["ux", "uy", "uz", "wx", "wy", "wz", "tov_a2", "effort", "effective_mass"].map(String::from));
    wr.write_record(&head)?;
    for w in &r.waypoints {
        let mut row = vec![fmt_f64(w.t), fmt_f64(w.s), w.phase.clone()];
        for v in [&w.q, &w.v, &w.a, &w.tau] {
            row.extend(v.iter().map(|x| fmt_f64(*x)));
        }
        for pose in [&w.base_from_grasp, &w.base_from_object] {
            let t = pose.translation.vector;
            let q = quaternion_w_positive(pose);
            row.extend([t.x, t.y, t.z, q.i, q.j, q.k, q.w].map(fmt_f64));
        }
        row.extend(w.direction.iter().map(|x| fmt_f64(*x)));
        row.extend([w.tov_a2, w.effort, w.effective_mass].map(fmt_f64));
        wr.write_record(&row)?;
    }
    wr.flush()
}

fn summary_csv(w: &mut dyn Write, outcomes: &[TaskOutcome], joints: &[&str]) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let mut head: Vec<String> = [
        "task",
        "grasp",
        "status",
        "detail",
        "h_tov",
        "h_tme",
        "h_tem",
        "l2_tov",
        "l2_tme",
        "l2_tem",
        "norm_tov",
        "norm_tme",
        "norm_tem",
        "min_limit_margin",
        "min_limit_margin_joint",
    ]
    .map(String::from)
    .to_vec();
    head.extend(joints.iter().map(|j| format!("peak_tau_frac_{j}")));
    wr.write_record(&head)?;
    for o in outcomes {
        for (r, n) in o.runs.iter().zip(&o.selection.normalised) {
            let mut row =
                vec![o.task.name.clone(), r.grasp.to_string(), r.status.label().to_string(), r.status.describe()];
            match &r.metrics {
                Some(m) => {
                    row.extend([m.h_tov, m.h_tme, m.h_tem, m.l2_tov, m.l2_tme, m.l2_tem].map(fmt_f64));
                    row.extend(n.map_or(["".to_string(), "".to_string(), "".to_string()], |n| n.map(fmt_f64)));
                    row.push(fmt_f64(m.min_limit_margin));
                    row.push(m.min_limit_margin_joint.clone());
                    row.extend(m.peak_torque_fraction.iter().map(|x| fmt_f64(*x)));
                }
                None => row.extend(std::iter::repeat_n(String::new(), 11 + joints.len())),
            }
            wr.write_record(&row)?;
        }
    }
    wr.flush()
}

fn write_bytes(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_atomic(path, |w| w.write_all(bytes)).map_err(anyhow::Error::from)
}

/// Write every output of an evaluation under `out`.
pub fn write_outputs(inputs: &Inputs, outcomes: &[TaskOutcome], norm: Norm, out: &Path) -> anyhow::Result<()> {
    let joints = inputs.setup.chain.joint_names();
    for o in outcomes {
        for r in o.runs.iter().filter(|r| !r.waypoints.is_empty()) {
            let path = out.join("waypoints").join(format!("{}_g{:02}.csv", o.task.name, r.grasp));
            write_atomic(&path, |w| waypoint_csv(w, &joints, r))?;
        }
    }
    let report = out.join("report");
    let sum = summary(inputs, outcomes, norm);
    write_bytes(&report.join("summary.json"), (serde_json::to_string_pretty(&sum)? + "\n").as_bytes())?;
    write_atomic(&report.join("summary.csv"), |w| summary_csv(w, outcomes, &joints))?;
    for o in outcomes {
        let numbers: Vec<usize> = o.runs.iter().map(|r| r.grasp).collect();
        let rows: Vec<Vec<f64>> =
            o.runs.iter().map(|r| r.waypoints.iter().map(|w| w.effective_mass).collect()).collect();
        let heat = plots::effective_mass_heatmap(
            &format!("{}: effective mass along the trajectory (kg)", o.task.name),
            &numbers,
            &rows,
        )
        .map_err(|e| anyhow::anyhow!("drawing the heatmap of {}: {e}", o.task.name))?;
        let lines = plots::normalised_metrics(
            &format!("{}: normalised metrics ({})", o.task.name, setting(inputs, norm)),
            &numbers,
            &o.selection.normalised,
        )
        .map_err(|e| anyhow::anyhow!("drawing the metrics of {}: {e}", o.task.name))?;
        let rel = plots::relative_effective_mass_heatmap(
            &format!("{}: effective mass relative to the mean over grasps", o.task.name),
            &numbers,
            &rows,
        )
        .map_err(|e| anyhow::anyhow!("drawing the relative heatmap of {}: {e}", o.task.name))?;
        for (stem, fig) in [
            (format!("{}_effective_mass", o.task.name), heat),
            (format!("{}_effective_mass_relative", o.task.name), rel),
            (format!("{}_metrics", o.task.name), lines),
        ] {
            write_bytes(&report.join(format!("{stem}.svg")), fig.svg.as_bytes())?;
            write_bytes(&report.join(format!("{stem}.png")), &fig.png)?;
        }
    }
    let md = report_md(inputs, outcomes, norm);
    write_bytes(&report.join("report.md"), md.as_bytes()).context("writing report.md")?;
    Ok(())
}

fn report_md(inputs: &Inputs, outcomes: &[TaskOutcome], norm: Norm) -> String {
    let s = &inputs.setup.scene;
    let mut md = String::new();
    let _ = writeln!(md, "# postgrasp report\n");
    if crate::interrupt::requested() {
        let _ = writeln!(
            md,
            "**This sweep was interrupted (Ctrl-C): runs marked `interrupted` did not run or were not written.**\n"
        );
    }
    let _ = writeln!(md, "Scene: `{}`. {}\n", s.source, s.description);
    let p = s.object.base_from_object.translation.vector;
    let _ = writeln!(
        md,
        "Object: {} kg box {:.3} x {:.3} x {:.3} m with its CoM at ({:.3}, {:.3}, {:.3}) m in the base frame; {} grasps; {}.\n",
        s.object.mass, s.object.size.x, s.object.size.y, s.object.size.z, p.x, p.y, p.z, inputs.grasps.len(), setting(inputs, norm)
    );
    let _ = writeln!(md, "H_TOV = ∫ a² ds (higher is better), H_TME = ∫ τᵀτ ds (N²·m², lower is better), H_TEM = ∫ m_e ds (kg, lower is better), s = t/T, trapezoid rule; normalised by the maximum over the grasps as in the paper. `margin` is the smallest distance of any joint to its limit along the path (rad); `τ/limit` the largest |τ_i| over the path as a fraction of joint i's URDF effort limit (values above 1 mean the published limit would be exceeded: with gravity on, Baxter's shoulder s1 carries the arm's weight near its 50 N·m limit, which the real robot relieves with a spring the URDF does not model).\n");
    let _ = writeln!(md, "## Best grasps\n\n| task | TOV | effort | effective mass | verdict |\n|---|---|---|---|---|");
    for o in outcomes {
        let b = |x: Option<usize>| x.map_or("-".to_string(), |g| g.to_string());
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            o.task.name,
            b(o.selection.best_tov),
            b(o.selection.best_tme),
            b(o.selection.best_tem),
            o.selection.verdict
        );
    }
    for o in outcomes {
        let _ = writeln!(md, "\n## {}: {}\n", o.task.name, o.task.description);
        let _ = writeln!(md, "```text{}```\n", tables(inputs, std::slice::from_ref(o), norm));
        let _ = writeln!(
            md,
            "![{0} metrics]({0}_metrics.png)\n\n![{0} effective mass]({0}_effective_mass.png)\n\n![{0} effective mass relative to the mean over grasps]({0}_effective_mass_relative.png)",
            o.task.name
        );
    }
    md
}
