//! CSV exporters: per-waypoint paths, per-run summaries, per-step simulation
//! logs, Pareto candidates. Numbers in shortest round-trip form ([`fmt_f64`]),
//! joint columns named by the chain's own joints.

use std::io::Write;

use crate::export::fmt_f64;
use crate::model::quaternion_w_positive;
use crate::pipeline::comparison::ParetoReport;
use crate::pipeline::{RunResult, TaskOutcome};
use crate::sim::{SimResult, SimSummary};
use crate::spatial::Pose;

fn pose_cells(pose: &Pose) -> [String; 7] {
    let t = pose.translation.vector;
    let q = quaternion_w_positive(pose);
    [t.x, t.y, t.z, q.i, q.j, q.k, q.w].map(fmt_f64)
}

/// A number, or an empty cell for `None`.
fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), fmt_f64)
}

fn joint_columns(prefixes: &[&str], joints: &[&str]) -> Vec<String> {
    prefixes.iter().flat_map(|p| joints.iter().map(move |j| format!("{p}{j}"))).collect()
}

/// `waypoints/<task>_gNN.csv`: t, s, phase, q, v, a, τ per joint, grasp and
/// object poses, ū, a², effort, m_e and the squeeze force the grasp needs
/// (empty without a grip model) at every waypoint.
pub fn waypoints(w: &mut dyn Write, joints: &[&str], r: &RunResult) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let mut head: Vec<String> = vec!["t".into(), "s".into(), "phase".into()];
    head.extend(joint_columns(&["q_", "v_", "a_", "tau_"], joints));
    head.extend(
        ["x", "y", "z", "qx", "qy", "qz", "qw", "obj_x", "obj_y", "obj_z", "obj_qx", "obj_qy", "obj_qz", "obj_qw"]
            .map(String::from),
    );
    head.extend(
        [
            "ux",
            "uy",
            "uz",
            "wx",
            "wy",
            "wz",
            "tov_a2",
            "effort",
            "effective_mass",
            "grip_force_required",
            "speed",
            "v_max",
        ]
        .map(String::from),
    );
    wr.write_record(&head)?;
    for w in &r.waypoints {
        let mut row = vec![fmt_f64(w.t), fmt_f64(w.s), w.phase.clone()];
        for v in [&w.q, &w.v, &w.a, &w.tau] {
            row.extend(v.iter().map(|x| fmt_f64(*x)));
        }
        row.extend(pose_cells(&w.base_from_grasp));
        row.extend(pose_cells(&w.base_from_object));
        row.extend(w.direction.iter().map(|x| fmt_f64(*x)));
        row.extend([w.tov_a2, w.effort, w.effective_mass].map(fmt_f64));
        row.push(opt(w.grip_force_required));
        row.extend([w.speed, w.v_max].map(fmt_f64));
        wr.write_record(&row)?;
    }
    wr.flush()
}

/// `report/summary.csv`: one row per run with its status, metrics, normalised
/// values, joint-limit margin and peak torque fractions.
pub fn run_summary(w: &mut dyn Write, outcomes: &[TaskOutcome], joints: &[&str]) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let mut head: Vec<String> = [
        "task",
        "grasp",
        "label",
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
        "grip_force_max",
        "grip_margin",
        "safe_time",
        "min_v_max",
    ]
    .map(String::from)
    .to_vec();
    head.extend(joint_columns(&["peak_tau_frac_"], joints));
    wr.write_record(&head)?;
    for o in outcomes {
        for (r, n) in o.runs.iter().zip(&o.selection.normalised) {
            let mut row = vec![
                o.task.name.clone(),
                r.grasp.to_string(),
                r.label.clone(),
                r.status.label().to_string(),
                r.status.describe(),
            ];
            match &r.metrics {
                Some(m) => {
                    row.extend([m.h_tov, m.h_tme, m.h_tem, m.l2_tov, m.l2_tme, m.l2_tem].map(fmt_f64));
                    row.extend(n.map_or(["".to_string(), "".to_string(), "".to_string()], |n| {
                        crate::metrics::objective::Objective::PAPER.map(|o| fmt_f64(n[o]))
                    }));
                    row.push(fmt_f64(m.min_limit_margin));
                    row.push(m.min_limit_margin_joint.clone());
                    row.extend([opt(m.grip_force_max), opt(m.grip_margin)]);
                    row.extend([m.safe_time, m.min_v_max].map(fmt_f64));
                    row.extend(m.peak_torque_fraction.iter().map(|x| fmt_f64(*x)));
                }
                None => row.extend(std::iter::repeat_n(String::new(), 15 + joints.len())),
            }
            wr.write_record(&row)?;
        }
    }
    wr.flush()
}

/// The step log's columns of a friction grasp: finger coordinates (m), each pad's normal and tangential force on the object (N) and contact
/// points, the object's slip in the hand (mm, deg).
const GRIP_COLUMNS: [&str; 10] = [
    "finger_pos_y",
    "finger_neg_y",
    "pad_pos_y_normal",
    "pad_pos_y_tangential",
    "pad_pos_y_points",
    "pad_neg_y_normal",
    "pad_neg_y_tangential",
    "pad_neg_y_points",
    "slip_mm",
    "slip_deg",
];

/// `sim/<task>_gNN.csv` (with `--step-logs`): one row per control step (and, for
/// a friction grasp, its finger, pad and slip columns).
pub fn sim_steps(w: &mut dyn Write, joints: &[&str], r: &SimResult) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let mut head: Vec<String> = vec!["t".into(), "phase".into(), "attached".into()];
    head.extend(joint_columns(&["q_", "v_", "q_ref_", "v_ref_", "a_ref_", "tau_", "tau_ff_"], joints));
    head.extend(["obj_x", "obj_y", "obj_z", "obj_qx", "obj_qy", "obj_qz", "obj_qw"].map(String::from));
    let grip = r.log.iter().any(|s| s.grip.is_some());
    if grip {
        head.extend(GRIP_COLUMNS.map(String::from));
    }
    wr.write_record(&head)?;
    for s in &r.log {
        let mut row = vec![fmt_f64(s.t), r.phases[s.phase].clone(), u8::from(s.attached).to_string()];
        for v in [&s.q, &s.v, &s.q_ref, &s.v_ref, &s.a_ref, &s.tau, &s.tau_ff] {
            row.extend(v.iter().map(|x| fmt_f64(*x)));
        }
        row.extend(pose_cells(&s.base_from_object));
        if grip {
            match &s.grip {
                Some(g) => {
                    row.extend(g.fingers.iter().map(|x| fmt_f64(*x)));
                    for p in &g.pads {
                        row.push(fmt_f64(p.normal));
                        row.push(fmt_f64(p.tangential.norm()));
                        row.push(p.points.to_string());
                    }
                    row.extend([g.slip_mm, g.slip_deg].map(fmt_f64));
                }
                None => row.extend(std::iter::repeat_n(String::new(), GRIP_COLUMNS.len())),
            }
        }
        wr.write_record(&row)?;
    }
    wr.flush()
}

/// `report/sim_summary.csv`: one row per simulated run.
pub fn sim_summary(w: &mut dyn Write, summaries: &[SimSummary], joints: &[&str]) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let mut head: Vec<String> = [
        "task",
        "grasp",
        "label",
        "status",
        "detail",
        "steps",
        "max_tracking_error",
        "max_object_error",
        "final_object_error",
        "saturation_steps",
        "replay_max",
        "replay_rms",
        "grasp_model",
        "max_slip_mm",
        "max_slip_deg",
        "grip_margin",
        "grip_agrees",
    ]
    .map(String::from)
    .to_vec();
    head.extend(joint_columns(&["rms_tau_diff_", "max_tau_diff_", "rel_rms_tau_diff_"], joints));
    wr.write_record(&head)?;
    for r in summaries {
        let mut row = vec![
            r.task.clone(),
            r.grasp.to_string(),
            r.label.clone(),
            r.status.label().to_string(),
            crate::export::markdown::sim_status_line(r) + &crate::export::markdown::grip_disagreement(r),
            r.steps.to_string(),
        ];
        // A run that never ran has no values: empty cells, not 0.
        let ran = |x: f64| if r.ran() { fmt_f64(x) } else { String::new() };
        row.extend([r.max_tracking_error, r.max_object_error, r.final_object_error].map(ran));
        row.push(if r.ran() { r.saturation_steps.to_string() } else { String::new() });
        row.extend([r.replay_max, r.replay_rms].map(ran));
        row.push(r.grasp_model.name().to_string());
        row.extend([opt(r.max_slip_mm), opt(r.max_slip_deg), opt(r.grip_margin)]);
        row.push(r.grip_agrees.map_or(String::new(), |a| a.to_string()));
        for v in [&r.rms_tau_diff, &r.max_tau_diff, &r.rel_rms_tau_diff] {
            // Runs that never ran (interrupted, ik_failed) have no per-joint values.
            row.extend((0..joints.len()).map(|i| v.get(i).map_or(String::new(), |x| fmt_f64(*x))));
        }
        wr.write_record(&row)?;
    }
    wr.flush()
}

/// `report/pareto_<task>.csv`: one row per candidate, a `cost_<objective>`
/// column per objective compared.
pub fn pareto_candidates(w: &mut dyn Write, report: &ParetoReport) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let mut head: Vec<String> = [
        "grasp",
        "label",
        "x",
        "y",
        "z",
        "qx",
        "qy",
        "qz",
        "qw",
        "closing_width",
        "feasible",
        "status",
        "reason",
        "h_tov",
        "h_tme",
        "h_tem",
        "grip_margin",
    ]
    .map(String::from)
    .to_vec();
    head.extend(report.objectives.iter().map(|o| format!("cost_{}", o.name())));
    head.extend(["rank", "support_margin", "weighted_sum_selectable"].map(String::from));
    wr.write_record(&head)?;
    for c in &report.candidates {
        let mut row = vec![c.grasp.to_string(), c.label.clone()];
        row.extend(c.position_in_object.iter().chain(&c.quaternion_in_object).map(|x| fmt_f64(*x)));
        row.extend([
            opt(c.closing_width),
            c.feasible.to_string(),
            c.status.clone(),
            c.reason.clone().unwrap_or_default(),
        ]);
        row.extend([opt(c.h_tov), opt(c.h_tme), opt(c.h_tem), opt(c.grip_margin)]);
        row.extend((0..report.objectives.len()).map(|k| opt(c.cost.as_ref().map(|v| v[k]))));
        row.extend([
            c.rank.map_or(String::new(), |r| r.to_string()),
            opt(c.support_margin),
            c.weighted_sum_selectable.map_or(String::new(), |b| b.to_string()),
        ]);
        wr.write_record(&row)?;
    }
    wr.flush()
}

/// A table of strings: a header and rows (the `dynamics` output).
pub fn table(w: &mut dyn Write, header: &[String], rows: &[Vec<String>]) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    wr.write_record(header)?;
    for r in rows {
        wr.write_record(r)?;
    }
    wr.flush()
}

/// `report/robust_<task>.csv`: one row per grasp: nominal status, the
/// probabilities, expected utility, CVaR, `p_best_<objective>`, and per metric
/// `<metric>_mean, _std, _q05, _q50, _q95, _nominal`.
pub fn robust(w: &mut dyn Write, r: &crate::pipeline::robust::RobustReport) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let best: Vec<String> =
        r.grasps.first().map(|g| crate::pipeline::robust::in_objective_order(&g.p_best)).unwrap_or_default();
    let metrics: Vec<String> =
        r.grasps.first().map(|g| crate::pipeline::robust::in_objective_order(&g.metrics)).unwrap_or_default();
    let mut head: Vec<String> =
        ["grasp", "label", "nominal_status", "p_infeasible", "p_front", "expected_utility", "cvar90_cost"]
            .map(String::from)
            .to_vec();
    head.extend(best.iter().map(|o| format!("p_best_{o}")));
    for m in &metrics {
        head.extend(["mean", "std", "q05", "q50", "q95", "nominal"].map(|s| format!("{m}_{s}")));
    }
    wr.write_record(&head)?;
    for g in &r.grasps {
        let mut row = vec![g.grasp.to_string(), g.label.clone(), g.nominal_status.clone()];
        row.extend([g.p_infeasible, g.p_front, g.expected_utility, g.cvar90_cost].map(fmt_f64));
        row.extend(best.iter().map(|o| fmt_f64(g.p_best[o])));
        for m in &metrics {
            let s = &g.metrics[m];
            row.extend([s.mean, s.std, s.q05, s.q50, s.q95].map(fmt_f64));
            row.push(opt(g.nominal.get(m).copied()));
        }
        wr.write_record(&row)?;
    }
    wr.flush()
}

/// `report/robust_claims.csv`: one row per claim.
pub fn claims(w: &mut dyn Write, c: &crate::pipeline::claims::ClaimsReport) -> std::io::Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    wr.write_record(["task", "objective", "grasp", "nominal", "holds"])?;
    for r in &c.claims {
        wr.write_record([
            r.claim.task.clone(),
            r.claim.objective.name().to_string(),
            r.claim.grasp.to_string(),
            r.nominal.to_string(),
            fmt_f64(r.holds),
        ])?;
    }
    wr.flush()
}

/// The chosen grasps of a Pareto report (the front, the weighted-sum choice and
/// the knee) as a candidate file that `--grasps FILE` reads back as they are:
/// `id,x,y,z,qx,qy,qz,qw` with each candidate's label as its id, in candidate
/// order, preceded by `#` lines saying which is which.
pub fn chosen_candidates(w: &mut dyn Write, report: &ParetoReport) -> std::io::Result<()> {
    let label = |n: usize| report.candidates.iter().find(|c| c.grasp == n).map_or(String::new(), |c| c.label.clone());
    let names: Vec<&str> = report.objectives.iter().map(|o| o.name()).collect();
    writeln!(w, "# postgrasp pareto: the chosen grasps of {} from {}", report.task, report.grasp_set)?;
    writeln!(w, "# objectives {} with weights {:?}", names.join(","), report.weights)?;
    let front: Vec<String> = report.front.iter().map(|&n| label(n)).collect();
    writeln!(w, "# front ({}): {}", front.len(), front.join("; "))?;
    writeln!(w, "# weighted-sum choice: {}", report.weighted_sum_choice.map_or("none".into(), label))?;
    writeln!(w, "# knee: {}", report.knee.map_or("none".into(), label))?;
    writeln!(w, "# tool pose in the object frame (m; quaternion qx,qy,qz,qw): postgrasp sweep --grasps THIS_FILE")?;
    let mut wr = csv::Writer::from_writer(w);
    wr.write_record(["id", "x", "y", "z", "qx", "qy", "qz", "qw"])?;
    let chosen =
        |n: usize| report.front.contains(&n) || report.weighted_sum_choice == Some(n) || report.knee == Some(n);
    for c in report.candidates.iter().filter(|c| chosen(c.grasp)) {
        let mut row = vec![c.label.clone()];
        row.extend(c.position_in_object.iter().chain(&c.quaternion_in_object).map(|x| fmt_f64(*x)));
        wr.write_record(&row)?;
    }
    wr.flush()
}
