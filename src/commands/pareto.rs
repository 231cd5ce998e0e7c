//! `postgrasp pareto`: the grasps of one task compared as a three-objective
//! problem, minimising `(1 − H_TOV/max, H_TME/max, H_TEM/max)` (the paper's
//! normalisation): Pareto ranks, which front grasps a weighted sum can select,
//! the weighted-sum choice for the user's weights, the knee, ideal and nadir.

use std::fmt::Write as _;
use std::path::PathBuf;

use serde::Serialize;

use crate::commands::dynamics::BadInput;
use crate::commands::evaluate::{evaluate_all, load_inputs, prepare_out_dir, progress_bar, Norm};
use crate::metrics::pareto::{ideal_nadir, knee, pareto_ranks, support_margin, weighted_sum_choice, Point};
use crate::model::quaternion_w_positive;
use crate::report::{fmt_f64, plots, write_atomic};
use crate::trial::RunStatus;

#[derive(Clone, Debug)]
pub struct ParetoArgs {
    pub scene: Option<PathBuf>,
    pub task: PathBuf,
    pub grasps: Option<Vec<usize>>,
    pub weights: [f64; 3],
    pub out: PathBuf,
    pub quiet: bool,
}

#[derive(Serialize)]
struct Candidate {
    grasp: usize,
    /// Tool pose in the object frame: position (m) and quaternion `[qx, qy, qz, qw]`.
    position_in_object: [f64; 3],
    quaternion_in_object: [f64; 4],
    feasible: bool,
    status: String,
    h_tov: Option<f64>,
    h_tme: Option<f64>,
    h_tem: Option<f64>,
    /// Minimised costs `(1 − H_TOV/max, H_TME/max, H_TEM/max)`.
    cost: Option<[f64; 3]>,
    rank: Option<usize>,
    /// `max_w min_q w·(q − p)` over the front (≥ 0: some weighted sum selects it).
    support_margin: Option<f64>,
    weighted_sum_selectable: Option<bool>,
}

#[derive(Serialize)]
struct ParetoSummary<'a> {
    task: &'a str,
    weights: [f64; 3],
    front: Vec<usize>,
    weighted_sum_choice: Option<usize>,
    knee: Option<usize>,
    unselectable_by_any_weighted_sum: Vec<usize>,
    ideal: Option<[f64; 3]>,
    nadir: Option<[f64; 3]>,
    candidates: Vec<Candidate>,
}

pub fn run(args: &ParetoArgs) -> anyhow::Result<()> {
    if args.weights.iter().any(|w| !w.is_finite() || *w < 0.0) || args.weights.iter().all(|w| *w == 0.0) {
        anyhow::bail!(BadInput(format!(
            "--weights must be three non-negative numbers, not all zero, got {:?}",
            args.weights
        )));
    }
    let inputs = load_inputs(args.scene.as_deref(), std::slice::from_ref(&args.task), args.grasps.as_deref(), None)?;
    prepare_out_dir(&args.out)?;
    let pb = progress_bar(inputs.grasps.len() as u64, args.quiet, "evaluating");
    let outcomes = evaluate_all(&inputs, Norm::Integral, &pb)?;
    pb.finish_and_clear();
    let o = &outcomes[0];
    let ok: Vec<usize> =
        (0..o.runs.len()).filter(|&i| o.runs[i].status == RunStatus::Ok && o.runs[i].metrics.is_some()).collect();
    let m = |i: usize| o.runs[i].metrics.as_ref().map(|m| [m.h_tov, m.h_tme, m.h_tem]);
    let max = (0..3).map(|k| ok.iter().filter_map(|&i| m(i)).map(|v| v[k]).fold(0.0f64, f64::max)).collect::<Vec<_>>();
    let cost_of = |v: [f64; 3]| -> Point {
        [1.0 - v[0] / max[0].max(1e-300), v[1] / max[1].max(1e-300), v[2] / max[2].max(1e-300)]
    };
    let points: Vec<Point> = ok.iter().filter_map(|&i| m(i)).map(cost_of).collect();
    let ranks = pareto_ranks(&points);
    let front_idx: Vec<usize> = (0..points.len()).filter(|&k| ranks[k] == 0).collect();
    let front: Vec<Point> = front_idx.iter().map(|&k| points[k]).collect();
    let margins: Vec<Option<f64>> = (0..points.len())
        .map(|k| front_idx.iter().position(|&f| f == k).map(|fi| support_margin(&front, fi)))
        .collect();
    let scale = points.iter().flat_map(|p| p.iter()).fold(0.0f64, |a, x| a.max(x.abs())).max(1e-300);
    let selectable = |k: usize| margins[k].map(|mg| mg >= -1e-12 * scale);
    let number = |k: usize| o.runs[ok[k]].grasp;
    let choice = weighted_sum_choice(&points, &args.weights).map(number);
    let knee_g = knee(&points, &ranks).map(number);
    let (ideal, nadir) = ideal_nadir(&points, &ranks).map_or((None, None), |(a, b)| (Some(a), Some(b)));
    let mut candidates = Vec::new();
    for (i, r) in o.runs.iter().enumerate() {
        let g = inputs.grasps.iter().find(|g| g.number == r.grasp).expect("runs are made from these grasps");
        let q = quaternion_w_positive(&g.object_from_grasp);
        let k = ok.iter().position(|&x| x == i);
        candidates.push(Candidate {
            grasp: r.grasp,
            position_in_object: g.object_from_grasp.translation.vector.into(),
            quaternion_in_object: [q.i, q.j, q.k, q.w],
            feasible: k.is_some(),
            status: r.status.describe(),
            h_tov: r.metrics.as_ref().map(|m| m.h_tov),
            h_tme: r.metrics.as_ref().map(|m| m.h_tme),
            h_tem: r.metrics.as_ref().map(|m| m.h_tem),
            cost: k.map(|k| points[k]),
            rank: k.map(|k| ranks[k]),
            support_margin: k.and_then(|k| margins[k]),
            weighted_sum_selectable: k.and_then(selectable),
        });
    }
    let unselectable: Vec<usize> = (0..points.len()).filter(|&k| selectable(k) == Some(false)).map(number).collect();
    let summary = ParetoSummary {
        task: &o.task.name,
        weights: args.weights,
        front: front_idx.iter().map(|&k| number(k)).collect(),
        weighted_sum_choice: choice,
        knee: knee_g,
        unselectable_by_any_weighted_sum: unselectable.clone(),
        ideal,
        nadir,
        candidates,
    };
    let report = args.out.join("report");
    let stem = format!("pareto_{}", o.task.name);
    let json = serde_json::to_string_pretty(&summary)? + "\n";
    write_atomic(&report.join(format!("{stem}.json")), |w| w.write_all(json.as_bytes()))?;
    write_atomic(&report.join(format!("{stem}.csv")), |w| {
        let mut wr = csv::Writer::from_writer(w);
        wr.write_record([
            "grasp",
            "x",
            "y",
            "z",
            "qx",
            "qy",
            "qz",
            "qw",
            "feasible",
            "status",
            "h_tov",
            "h_tme",
            "h_tem",
            "cost_tov",
            "cost_tme",
            "cost_tem",
            "rank",
            "support_margin",
            "weighted_sum_selectable",
        ])?;
        let opt = |x: Option<f64>| x.map_or(String::new(), fmt_f64);
        for c in &summary.candidates {
            let mut row = vec![c.grasp.to_string()];
            row.extend(c.position_in_object.iter().chain(&c.quaternion_in_object).map(|x| fmt_f64(*x)));
            row.extend([c.feasible.to_string(), c.status.clone(), opt(c.h_tov), opt(c.h_tme), opt(c.h_tem)]);
            row.extend((0..3).map(|k| opt(c.cost.map(|v| v[k]))));
            row.extend([
                c.rank.map_or(String::new(), |r| r.to_string()),
                opt(c.support_margin),
                c.weighted_sum_selectable.map_or(String::new(), |b| b.to_string()),
            ]);
            wr.write_record(&row)?;
        }
        wr.flush()
    })?;
    let fig_points: Vec<plots::ParetoPoint> = (0..points.len())
        .map(|k| plots::ParetoPoint {
            label: number(k).to_string(),
            cost: points[k],
            rank: ranks[k],
            supported: selectable(k).unwrap_or(true),
        })
        .collect();
    for (name, fig) in [
        (
            "projections",
            plots::pareto_projections(
                &format!(
                    "{}: grasps in objective space (red: Pareto front; ring: no weighted sum selects it)",
                    o.task.name
                ),
                &fig_points,
            ),
        ),
        (
            "parallel",
            plots::parallel_coordinates(
                &format!("{}: parallel coordinates (red: Pareto front)", o.task.name),
                &fig_points,
            ),
        ),
    ] {
        let fig = fig.map_err(|e| anyhow::anyhow!("drawing the Pareto {name} figure: {e}"))?;
        write_atomic(&report.join(format!("{stem}_{name}.svg")), |w| w.write_all(fig.svg.as_bytes()))?;
        write_atomic(&report.join(format!("{stem}_{name}.png")), |w| w.write_all(&fig.png))?;
    }
    if !args.quiet {
        let mut s = String::new();
        let _ = writeln!(s, "{}: {} ({} grasps, {} feasible)", o.task.name, o.task.description, o.runs.len(), ok.len());
        let _ = writeln!(
            s,
            "{:>5} {:>10} {:>10} {:>10} {:>5} {:>12}  status",
            "grasp", "1-TOV/max", "TME/max", "TEM/max", "rank", "selectable"
        );
        for c in &summary.candidates {
            match (c.cost, c.rank) {
                (Some(v), Some(r)) => {
                    let sel = match c.weighted_sum_selectable {
                        Some(true) => "yes",
                        Some(false) => "NO",
                        None => "-",
                    };
                    let _ = writeln!(
                        s,
                        "{:>5} {:>10.5} {:>10.5} {:>10.5} {:>5} {:>12}  ok",
                        c.grasp, v[0], v[1], v[2], r, sel
                    );
                }
                _ => {
                    let _ = writeln!(
                        s,
                        "{:>5} {:>10} {:>10} {:>10} {:>5} {:>12}  {}",
                        c.grasp, "-", "-", "-", "-", "-", c.status
                    );
                }
            }
        }
        let g = |x: Option<usize>| x.map_or("-".into(), |v| v.to_string());
        let _ = writeln!(
            s,
            "Pareto front: grasps {:?}; weighted sum {:?}: grasp {}; knee: grasp {}",
            summary.front,
            args.weights,
            g(choice),
            g(knee_g)
        );
        if !unselectable.is_empty() {
            let _ = writeln!(s, "Pareto-optimal but no weighted sum selects: grasps {unselectable:?}");
        }
        let _ = writeln!(s, "wrote {}", report.join(format!("{stem}.json")).display());
        print!("{s}");
    }
    Ok(())
}
