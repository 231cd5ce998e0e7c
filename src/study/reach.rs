//! `postgrasp reach`: where on the table can the object stand so that every
//! (task, grasp) run is reachable with every joint inside its limits by a margin?
//! Scans the object's CoM over a grid in x and y (height fixed by the table).

use std::fmt::Write as _;

use rayon::prelude::*;

use crate::error::{BadInput, Interrupted, StudyResult};
use crate::pipeline::{evaluate_run_with, Detail, InputSpec, Inputs, RunStatus};
use crate::planning::Limits;

#[derive(Clone, Debug)]
/// What `reach` scans.
pub struct ReachOptions {
    /// Scene file (`None`: the embedded paper scene).
    pub scene: Option<std::path::PathBuf>,
    /// Task files (empty: the paper's three).
    pub tasks: Vec<std::path::PathBuf>,
    /// Half-width of the scan around the scene's object position (m).
    pub span: f64,
    /// Grid spacing (m).
    pub step: f64,
    /// Required margin to every joint limit (rad).
    pub margin: f64,
    /// No progress bar.
    pub quiet: bool,
    /// Bounds on the sizes the inputs imply.
    pub limits: Limits,
}

/// One scanned object position.
#[derive(Clone, Debug)]
pub struct ReachCell {
    /// Object CoM x in the base frame (m).
    pub x: f64,
    /// Object CoM y in the base frame (m).
    pub y: f64,
    /// Smallest joint-limit margin over all runs (−∞ if a run failed).
    pub worst_margin: f64,
    /// The joint of the worst margin, or the status of a failed run.
    pub limiting_joint: String,
    /// Runs that did not end `ok`.
    pub failed_runs: usize,
    /// Some of its runs did not run (Ctrl-C): the cell is incomplete.
    pub interrupted: bool,
}

/// Scan the grid: every cell's worst margin, and the printed table.
pub fn scan_reach(args: &ReachOptions) -> StudyResult<(Vec<ReachCell>, String)> {
    if !(args.step.is_finite() && args.step > 0.0 && args.span.is_finite() && args.span >= 0.0) {
        return Err(BadInput(format!(
            "--step must be positive and --span non-negative, got {:?} and {:?}",
            args.step, args.span
        ))
        .into());
    }
    if !(args.margin.is_finite() && args.margin >= 0.0) {
        return Err(BadInput(format!("--margin must be a finite angle >= 0 rad, got {:?}", args.margin)).into());
    }
    let side = 2.0 * (args.span / args.step + 1e-9).floor() + 1.0;
    args.limits.check_input("--span / --step", "grid points", side * side, args.limits.reach_points)?;
    let spec =
        InputSpec { scene: args.scene.clone(), tasks: args.tasks.clone(), limits: args.limits, ..InputSpec::default() };
    let inputs = Inputs::load(&spec)?;
    let centre = inputs.setup.scene.object.base_from_object.translation.vector;
    let n = (args.span / args.step + 1e-9).floor() as i64;
    // The grid streams row by row (x fixed, every y in parallel): memory grows
    // with the positions scanned, never with the grid's size up front.
    let side_cells = 2 * n + 1;
    let pb = super::Console::new(args.quiet).bar((side_cells * side_cells) as u64, "scanning");
    let mut results: Vec<ReachCell> = Vec::new();
    for kx in -n..=n {
        if crate::pipeline::interrupt::requested() {
            break;
        }
        let x = centre.x + kx as f64 * args.step;
        let row: Vec<ReachCell> = (-n..=n)
            .into_par_iter()
            .map(|ky| -> StudyResult<ReachCell> {
                let y = centre.y + ky as f64 * args.step;
                let mut setup = inputs.setup.clone();
                setup.scene.object.base_from_object.translation.vector.x = x;
                setup.scene.object.base_from_object.translation.vector.y = y;
                let mut cell = ReachCell {
                    x,
                    y,
                    worst_margin: f64::INFINITY,
                    limiting_joint: String::new(),
                    failed_runs: 0,
                    interrupted: false,
                };
                for task in &inputs.tasks {
                    for g in &inputs.grasps {
                        let r = evaluate_run_with(&setup, task, g, Detail::Summary)?;
                        match (&r.status, &r.metrics) {
                            (RunStatus::Interrupted, _) => cell.interrupted = true,
                            (RunStatus::Ok, Some(m)) => {
                                if m.min_limit_margin < cell.worst_margin {
                                    cell.worst_margin = m.min_limit_margin;
                                    cell.limiting_joint = m.min_limit_margin_joint.clone();
                                }
                            }
                            _ => {
                                cell.failed_runs += 1;
                                cell.worst_margin = f64::NEG_INFINITY;
                                cell.limiting_joint = r.status.label().to_string();
                            }
                        }
                    }
                }
                pb.inc(1);
                Ok(cell)
            })
            .collect::<StudyResult<_>>()?;
        results.extend(row);
    }
    pb.finish_and_clear();
    crate::pipeline::interrupt::test_point("runs_done");
    let runs = inputs.tasks.len() * inputs.grasps.len();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "object CoM scan around ({:.3}, {:.3}) m at z = {:.3} m, {} runs per position, required margin {} rad",
        centre.x, centre.y, centre.z, runs, args.margin
    );
    let _ = writeln!(s, "{:>8} {:>8} {:>13} {:>10} {:>7}  joint", "x", "y", "worst margin", "failed", "ok?");
    for c in &results {
        let ok = c.failed_runs == 0 && c.worst_margin >= args.margin;
        let _ = writeln!(
            s,
            "{:>8.3} {:>8.3} {:>13.4} {:>10} {:>7}  {}",
            c.x,
            c.y,
            c.worst_margin,
            c.failed_runs,
            if ok { "yes" } else { "no" },
            c.limiting_joint
        );
    }
    let here = results.iter().find(|c| (c.x - centre.x).abs() < 1e-12 && (c.y - centre.y).abs() < 1e-12);
    if let Some(c) = here {
        let _ = writeln!(
            s,
            "scene position ({:.3}, {:.3}): worst margin {:.4} rad ({}), {} failed runs",
            c.x, c.y, c.worst_margin, c.limiting_joint, c.failed_runs
        );
    }
    if let Some(best) = results
        .iter()
        .filter(|c| c.failed_runs == 0)
        .max_by(|a, b| a.worst_margin.total_cmp(&b.worst_margin).then(b.x.total_cmp(&a.x)).then(b.y.total_cmp(&a.y)))
    {
        let _ = writeln!(
            s,
            "largest worst margin: {:.4} rad ({}) at ({:.3}, {:.3})",
            best.worst_margin, best.limiting_joint, best.x, best.y
        );
    }
    let good = results.iter().filter(|c| c.failed_runs == 0 && c.worst_margin >= args.margin).count();
    let _ = writeln!(s, "{good} of {} positions reach every run with margin >= {} rad", results.len(), args.margin);
    Ok((results, s))
}

/// Run `reach`: the printed table of a complete scan.
pub fn reach_table(args: &ReachOptions) -> StudyResult<String> {
    let (cells, text) = scan_reach(args)?;
    let n = (args.span / args.step + 1e-9).floor() as usize;
    let total = (2 * n + 1) * (2 * n + 1);
    if cells.len() < total || cells.iter().any(|c| c.interrupted) {
        let done = cells.iter().filter(|c| !c.interrupted).count();
        return Err(Interrupted(format!(
            "reach interrupted: {done} of {total} positions were scanned; no table printed"
        ))
        .into());
    }
    Ok(text)
}
