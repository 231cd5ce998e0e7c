//! Text exporters: the tables printed on the terminal, `report/report.md`
//! (built in one pass: the evaluation, then the simulation section when there
//! is one) and the Pareto printout.

use std::fmt::Write as _;

use crate::metrics::objective::{Norm, Objective};
use crate::pipeline::comparison::ParetoReport;
use crate::pipeline::{Inputs, TaskOutcome};
use crate::planning::Task;
use crate::sim::{SimStatus, SimSummary};

fn setting(inputs: &Inputs, norm: Norm) -> String {
    format!(
        "gravity {}, {} of each metric",
        if inputs.setup.gravity() { "on" } else { "off" },
        match norm {
            Norm::Integral => "integral",
            Norm::L2 => "L2 norm",
        }
    )
}

/// The title of a task's normalised-metrics figure.
#[must_use]
pub fn metrics_figure_title(inputs: &Inputs, task: &Task, norm: Norm) -> String {
    format!("{}: normalised metrics ({})", task.name, setting(inputs, norm))
}

/// The grasp with the largest grip margin among the task's evaluated runs (ties to the lowest number).
#[must_use]
pub fn best_grip(o: &TaskOutcome) -> Option<(usize, f64)> {
    o.runs
        .iter()
        .zip(&o.selection.normalised)
        .filter(|(_, n)| n.is_some())
        .filter_map(|(r, _)| Some((r.grasp, r.metrics.as_ref()?.grip_margin?)))
        .fold(None, |best, (g, m)| match best {
            Some((_, bm)) if bm >= m => best,
            _ => Some((g, m)),
        })
}

/// `  <label>` after a row's status for a grasp of a set other than the
/// scene's (whose grasps are labelled `paper N`, their number says it all).
fn label_suffix(grasp: usize, label: &str) -> String {
    if label == format!("paper {grasp}") {
        String::new()
    } else {
        format!("  {label}")
    }
}

/// The per-task tables printed to the terminal (and embedded in report.md).
#[must_use]
pub fn tables(inputs: &Inputs, outcomes: &[TaskOutcome], norm: Norm) -> String {
    let mut s = String::new();
    for o in outcomes {
        let _ = writeln!(s, "\n{}: {} ({})", o.task.name, o.task.description, setting(inputs, norm));
        let _ = writeln!(
            s,
            "{:>5} {:>11} {:>12} {:>10} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6}  status",
            "grasp", "H_TOV", "H_TME", "H_TEM", "TOV/max", "TME/max", "TEM/max", "margin", "τ/limit", "grip"
        );
        for ((r, n), mark) in o.runs.iter().zip(&o.selection.normalised).zip(&o.marks) {
            match (&r.metrics, n) {
                (Some(m), Some(n)) => {
                    let v = match norm {
                        Norm::Integral => [m.h_tov, m.h_tme, m.h_tem],
                        Norm::L2 => [m.l2_tov, m.l2_tme, m.l2_tem],
                    };
                    let peak = m.peak_torque_fraction.iter().copied().fold(0.0, f64::max);
                    let _ = writeln!(
                        s,
                        "{:>5} {:>11.6} {:>12.4} {:>10.5} {:>8.4} {:>8.4} {:>8.4} {:>8.3} {:>8.3} {:>6}  {}{}",
                        r.grasp,
                        v[0],
                        v[1],
                        v[2],
                        n[Objective::Tov],
                        n[Objective::Tme],
                        n[Objective::Tem],
                        m.min_limit_margin,
                        peak,
                        m.grip_margin.map_or("-".to_string(), |g| format!("{g:.2}")),
                        r.status.label(),
                        mark.as_ref().map_or(String::new(), |t| format!(", {}", t.describe()))
                            + &label_suffix(r.grasp, &r.label)
                    );
                }
                _ => {
                    let _ = writeln!(
                        s,
                        "{:>5} {:>11} {:>12} {:>10} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6}  {}{}",
                        r.grasp,
                        "-",
                        "-",
                        "-",
                        "-",
                        "-",
                        "-",
                        "-",
                        "-",
                        "-",
                        r.status.describe(),
                        mark.as_ref().map_or(String::new(), |t| format!("; {}", t.describe()))
                            + &label_suffix(r.grasp, &r.label)
                    );
                }
            }
        }
        let b = |x: Option<usize>| x.map_or("-".to_string(), |g| g.to_string());
        let grip = best_grip(o).map_or(String::new(), |(g, m)| format!(", grip grasp {g} (margin {m:.2})"));
        let _ = writeln!(
            s,
            "best: TOV grasp {}, effort grasp {}, effective mass grasp {}{grip}; {}",
            b(o.selection.best_tov),
            b(o.selection.best_tme),
            b(o.selection.best_tem),
            o.selection.verdict
        );
    }
    s
}

/// The evaluation part of `report/report.md`.
#[must_use]
pub fn evaluation_report(inputs: &Inputs, outcomes: &[TaskOutcome], norm: Norm, interrupted: bool) -> String {
    let s = &inputs.setup.scene;
    let mut md = String::new();
    let _ = writeln!(md, "# postgrasp report\n");
    if interrupted {
        let _ = writeln!(
            md,
            "**This sweep was interrupted (Ctrl-C): runs marked `interrupted` did not run or were not written.**\n"
        );
    }
    let _ = writeln!(md, "Scene: `{}`. {}\n", s.source, s.description);
    if !s.has_gripper {
        let _ = writeln!(md, "{NO_GRIPPER}\n");
    }
    let p = s.object.base_from_object.translation.vector;
    let _ = writeln!(
        md,
        "Object: {} kg box {:.3} x {:.3} x {:.3} m with its CoM at ({:.3}, {:.3}, {:.3}) m in the base frame; {} grasps; {}.\n",
        s.object.mass, s.object.size.x, s.object.size.y, s.object.size.z, p.x, p.y, p.z, inputs.grasps.len(), setting(inputs, norm)
    );
    let _ = writeln!(md, "H_TOV = ∫ a² ds (higher is better), H_TME = ∫ τᵀτ ds (N²·m², lower is better), H_TEM = ∫ m_e ds (kg, lower is better), s = t/T, trapezoid rule; normalised by the maximum over the grasps as in the paper. `margin` is the smallest distance of any joint to its limit along the path (rad); `τ/limit` the largest |τ_i| over the path as a fraction of joint i's URDF effort limit (values above 1 mean the published limit would be exceeded{}). `grip` is the grip margin: the squeeze force the gripper has over the largest the grasp needs along the path to hold the object by friction (at least 1: it holds; `-` when the scene's `[gripper]` gives no `force` and `friction`).\n", if inputs.setup.tree.name == "baxter" { ": with gravity on, Baxter's shoulder s1 carries the arm's weight near its 50 N·m limit, which the real robot relieves with a spring the URDF does not model" } else { "" });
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

/// What report.md and the terminal say for a scene without `[gripper]`.
pub const NO_GRIPPER: &str = "The scene has no `[gripper]`: no gripper checks were made (opening range, fingers and palm against the object and the table; the object is welded to the tool frame).";

/// The grip margin's prediction against the friction simulation, one line
/// for the terminal and report.md, each disagreement named.
#[must_use]
pub fn grip_agreement_line(a: &crate::sim::grip::GripAgreement) -> String {
    use crate::sim::grip::{PREDICTS_HOLD, PREDICTS_SLIP};
    let share = if a.comparable > 0 { 100.0 * a.agree as f64 / a.comparable as f64 } else { f64::NAN };
    let mut s = format!(
        "Grip margin against the friction simulation: {} of {} comparable runs agree ({share:.0} %; a margin of at least {PREDICTS_HOLD} predicts a hold, below {PREDICTS_SLIP} a slip, between them no prediction).",
        a.agree, a.comparable
    );
    if !a.disagreements.is_empty() {
        let named: Vec<String> = a
            .disagreements
            .iter()
            .map(|(m, r)| {
                let predicted = if *m >= PREDICTS_HOLD { "a hold" } else { "a slip" };
                format!(
                    "{} grasp {}: margin {m:.2} predicts {predicted}, simulated {}",
                    r.task,
                    r.label,
                    sim_status_line(r)
                )
            })
            .collect();
        let _ = write!(s, " {} disagree: {}.", a.disagreements.len(), named.join("; "));
    }
    s
}

/// What follows a run's status when its simulation disagrees with the grip
/// margin's prediction (`; the grip margin 1.35 predicts a hold`), else nothing.
#[must_use]
pub fn grip_disagreement(r: &SimSummary) -> String {
    match (r.grip_agrees, r.grip_margin) {
        (Some(false), Some(m)) => {
            let predicted = if m >= crate::sim::grip::PREDICTS_HOLD { "a hold" } else { "a slip" };
            format!("; the grip margin {m:.2} predicts {predicted}")
        }
        _ => String::new(),
    }
}

/// One line per simulated run for the terminal and report.md.
#[must_use]
pub fn sim_comparison_table(summaries: &[SimSummary]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>6} {:>5} {:>10} {:>10} {:>10} {:>10} {:>11} {:>6} {:>10}  status",
        "task", "grasp", "track", "obj err", "placed", "max |Δτ|", "rel RMS Δτ", "sat", "replay"
    );
    for r in summaries {
        if !r.ran() {
            let empty: String = [10, 10, 10, 10, 11, 6, 10].iter().map(|w| format!(" {:>w$}", "-")).collect();
            let _ = writeln!(
                s,
                "{:>6} {:>5}{empty}  {}{}",
                r.task,
                r.grasp,
                sim_status_line(r),
                label_suffix(r.grasp, &r.label)
            );
            continue;
        }
        let max_dtau = r.max_tau_diff.iter().copied().fold(0.0, f64::max);
        let rel = r.rel_rms_tau_diff.iter().copied().fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "{:>6} {:>5} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>11.2e} {:>6} {:>10}  {}{}{}",
            r.task,
            r.grasp,
            r.max_tracking_error,
            r.max_object_error,
            r.final_object_error,
            max_dtau,
            rel,
            r.saturation_steps,
            // A friction grasp has no replay check (the pads' forces act on the arm).
            if r.replay_max.is_finite() { format!("{:.2e}", r.replay_max) } else { "-".into() },
            sim_status_line(r),
            grip_disagreement(r),
            label_suffix(r.grasp, &r.label)
        );
    }
    s
}

/// A simulated run's status in words.
#[must_use]
pub fn sim_status_line(r: &SimSummary) -> String {
    match &r.status {
        SimStatus::Ok => "ok".into(),
        SimStatus::IkFailed(f) => {
            format!(
                "ik_failed in {} at t = {:.3} s (waypoint {}, {:.2e} m)",
                f.phase, f.time, f.waypoint, f.position_error
            )
        }
        SimStatus::Saturated { steps, first_time, joint } => {
            format!("saturated: {steps} steps, first {joint} at t = {first_time:.3} s")
        }
        SimStatus::Diverged { time, joint, error } => {
            format!("diverged: {joint} off by {error:.3} rad at t = {time:.3} s")
        }
        SimStatus::Misplaced { error } => format!("misplaced by {error:.4} m"),
        SimStatus::Slipped { time, max_mm, max_deg } => {
            format!("slipped in the hand from t = {time:.3} s: up to {max_mm:.1} mm and {max_deg:.1} deg")
        }
        SimStatus::Dropped { time } => format!("dropped at t = {time:.3} s"),
        SimStatus::Interrupted if r.steps == 0 => "interrupted before its first step (nothing written)".into(),
        SimStatus::Interrupted => format!("interrupted after {} steps (nothing written)", r.steps),
        SimStatus::Infeasible { reason } => format!("infeasible, not simulated: {reason}"),
    }
}

/// The simulation section of `report/report.md`; `figure` is the torque figure's (title, file stem).
#[must_use]
pub fn simulation_report(inputs: &Inputs, summaries: &[SimSummary], figure: Option<(&str, &str)>) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "\n## Simulation versus the analytic core\n");
    let _ = writeln!(md, "rapier3d-f64 multibody, dt = {} s, computed torque (kp = {}, kd = {}), torque limits from the URDF. `track`: max joint tracking error (rad); `obj err`: max distance of the object from its planned path during the task (m); `placed`: final distance from the place target (m); `Δτ` = applied − analytic feed-forward `RNEA(q_ref, v_ref, a_ref)` (N·m; relative RMS per joint, largest joint shown); `replay`: max |RNEA(q_k, v_k, (v_{{k+1}} − v_k)/dt) − τ_k| from the simulator's own states (N·m).\n", summaries.first().map_or(1e-3, |s| s.dt), inputs.setup.scene.controller.kp, inputs.setup.scene.controller.kd);
    let _ = writeln!(md, "```text\n{}```\n", sim_comparison_table(summaries));
    if let Some((title, stem)) = figure {
        let _ = writeln!(md, "![{title}]({stem}.png)");
    }
    md
}

/// The printed Pareto report: every candidate for small sets, the front and the
/// rejection counts for large ones.
#[must_use]
pub fn pareto_text(s: &ParetoReport, task: &Task, json: &std::path::Path) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} ({} candidates from {}, {} feasible)",
        task.name, task.description, s.candidate_count, s.grasp_set, s.feasible_count
    );
    if !s.rejected_by.is_empty() {
        let parts: Vec<String> = s.rejected_by.iter().map(|(k, n)| format!("{k} {n}")).collect();
        let _ = writeln!(out, "rejected: {}", parts.join(", "));
    }
    let all = s.candidates.len() <= 30;
    if !all {
        let _ = writeln!(out, "the Pareto front (every candidate is in the JSON and CSV):");
    }
    let mut head = format!("{:>5} {:<24}", "grasp", "label");
    for o in &s.objectives {
        let _ = write!(head, " {:>13}", o.cost_label());
    }
    let _ = writeln!(out, "{head} {:>5} {:>10}  status", "rank", "selectable");
    for c in s.candidates.iter().filter(|c| all || c.rank == Some(0)) {
        let label: String = c.label.chars().take(24).collect();
        let mut row = format!("{:>5} {label:<24}", c.grasp);
        match (&c.cost, c.rank) {
            (Some(v), Some(r)) => {
                let sel = match c.weighted_sum_selectable {
                    Some(true) => "yes",
                    Some(false) => "NO",
                    None => "-",
                };
                for x in v {
                    let _ = write!(row, " {x:>13.5}");
                }
                let _ = writeln!(out, "{row} {r:>5} {sel:>10}  ok");
            }
            _ => {
                for _ in &s.objectives {
                    let _ = write!(row, " {:>13}", "-");
                }
                let _ = writeln!(out, "{row} {:>5} {:>10}  {}", "-", "-", c.reason.as_deref().unwrap_or("-"));
            }
        }
    }
    let g = |x: Option<usize>| x.map_or("-".into(), |v| v.to_string());
    let _ = writeln!(
        out,
        "Pareto front: grasps {:?}; weighted sum of {} with weights {:?}: grasp {}; knee: grasp {}",
        s.front,
        s.objectives.iter().map(|o| o.name()).collect::<Vec<_>>().join(","),
        s.weights,
        g(s.weighted_sum_choice),
        g(s.knee)
    );
    if !s.unselectable_by_any_weighted_sum.is_empty() {
        let _ = writeln!(
            out,
            "Pareto-optimal but no weighted sum selects: grasps {:?}",
            s.unselectable_by_any_weighted_sum
        );
    }
    let _ = writeln!(out, "wrote {}", json.display());
    out
}

/// The printed summary of `robust`: per task the grasps' probabilities and the
/// choices, the rankings' agreement with the nominal scene and the most
/// sensitive keys; the claims, if any.
#[must_use]
pub fn robust_text(
    reports: &[crate::pipeline::robust::RobustReport],
    claims: Option<&crate::pipeline::claims::ClaimsReport>,
) -> String {
    let mut s = String::new();
    for r in reports {
        let names: Vec<String> =
            r.grasps.first().map(|g| crate::pipeline::robust::in_objective_order(&g.p_best)).unwrap_or_default();
        let _ = writeln!(
            s,
            "\n{}: {} samples of {} ({}), {} checks",
            r.task,
            r.samples,
            r.vary,
            r.design,
            match r.feasibility {
                crate::pipeline::robust::Feasibility::Filter => "feasibility-filter",
                crate::pipeline::robust::Feasibility::Pipeline => "pipeline",
            }
        );
        let mut head = format!("{:>5}", "grasp");
        for n in &names {
            let _ = write!(head, " {:>9}", format!("best {n}"));
        }
        let _ = writeln!(s, "{head} {:>7} {:>7} {:>7} {:>7}  nominal", "front", "E[U]", "CVaR90", "infeas");
        for g in &r.grasps {
            let mut row = format!("{:>5}", g.grasp);
            for n in &names {
                let _ = write!(row, " {:>9.3}", g.p_best[n]);
            }
            let _ = writeln!(
                s,
                "{row} {:>7.3} {:>7.3} {:>7.3} {:>7.3}  {}",
                g.p_front, g.expected_utility, g.cvar90_cost, g.p_infeasible, g.nominal_status
            );
        }
        let b = |x: Option<usize>| x.map_or("-".to_string(), |g| g.to_string());
        let _ = writeln!(
            s,
            "choice ({}; weights {:?}): nominal grasp {}, robust by expected utility grasp {}, by CVaR90 grasp {}; no feasible grasp in {:.1} % of samples",
            r.objectives.iter().map(|o| o.name()).collect::<Vec<_>>().join(","),
            r.weights,
            b(r.nominal_choice),
            b(r.robust_choice_expected_utility),
            b(r.robust_choice_cvar90),
            100.0 * r.p_no_feasible
        );
        let agree: Vec<String> = r.rank_agreement.iter().map(|(k, a)| format!("{k} {:.2}", a.mean)).collect();
        let _ = writeln!(s, "ranking vs nominal, mean Kendall tau-b: {}", agree.join(", "));
        let keys: Vec<String> = r.most_sensitive_key.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        if !keys.is_empty() {
            let _ = writeln!(s, "key that moves each ranking most: {}", keys.join(", "));
        }
    }
    if let Some(c) = claims {
        let _ = writeln!(s, "\nclaims ({}):", c.description);
        for r in &c.claims {
            let _ = writeln!(
                s,
                "  {} {} grasp {}: holds in {:.1} % of samples (nominal: {})",
                r.claim.task,
                r.claim.objective.name(),
                r.claim.grasp,
                100.0 * r.holds,
                if r.nominal { "holds" } else { "does not" }
            );
        }
        let _ = writeln!(s, "nominal scene: {} of {} claims", c.nominal_agreement, c.claims.len());
        if let Some(v) = c.best_variants.first() {
            let _ = writeln!(s, "best sample {}: {} of {} claims", v.sample, v.agreement, c.claims.len());
        }
    }
    s
}
