//! Regression gates (`--check`): a scene's `[checks]`
//! ([`crate::planning::checks::ChecksSpec`]) evaluated on a run set's results,
//! one [`Gate`] per run and figure, in the run set's order, so that a lab's CI
//! can hold "the simulation of my arm still agrees with the model, and grasp 4
//! still holds". Written as `report/checks.json` and `report/junit.xml`
//! ([`junit_xml`]); a failed gate makes the command exit 1.

use serde::Serialize;

use crate::error::BadInput;
use crate::pipeline::sweep::TaskOutcome;
use crate::pipeline::{Inputs, RunStatus};
use crate::planning::checks::{run_key, ChecksSpec};
use crate::sim::{SimStatus, SimSummary};

/// One gate on one run (or one task, for `best`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Gate {
    /// `"<task>:<grasp>"`, or `"<task>"` for a best-grasp gate.
    pub run: String,
    /// The figure: a `[checks]` key, with the joint for a per-joint torque gate.
    pub figure: String,
    /// The value found (a number, a status or a grasp number).
    pub value: serde_json::Value,
    /// The limit (`<= x`, `>= x`, `== s`, `in [..]`).
    pub limit: String,
    /// Whether it holds.
    pub passed: bool,
}

impl Gate {
    /// One line: run, figure, value and limit.
    #[must_use]
    pub fn line(&self) -> String {
        format!("{} {}: {} (limit {})", self.run, self.figure, self.value, self.limit)
    }
}

/// Every gate of a run set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GateReport {
    /// The command (`evaluate`, `sweep`).
    pub command: String,
    /// Where the gates came from (the scene or the `--checks` file).
    pub source: String,
    /// Gates evaluated.
    pub tests: usize,
    /// Gates that failed.
    pub failures: usize,
    /// Gates of the spec that name runs outside this run set, so do not apply.
    pub not_applied: Vec<String>,
    /// Every gate, in run order.
    pub gates: Vec<Gate>,
}

/// Refuse gates that name a grasp the scene does not define, or a joint the
/// chain does not have (before anything runs). Gates on runs outside this run
/// set (another task file, grasps not selected) do not apply: they are listed
/// by [`not_applied`].
pub fn validate(spec: &ChecksSpec, inputs: &Inputs, source: &str) -> Result<(), BadInput> {
    let bad = |key: &str, why: String| BadInput(format!("{source}: checks.{key}: {why}"));
    let defined: Vec<usize> = inputs.setup.scene.grasps.iter().map(|g| g.number).collect();
    let grasp_ok = |g: usize| defined.contains(&g) || inputs.grasps.iter().any(|x| x.number == g);
    let runs = spec.simulated_expect.keys().map(|k| ("simulated_expect", k));
    for (table, key) in runs.chain(spec.analytic_expect.keys().map(|k| ("analytic_expect", k))) {
        let (_, grasp) = run_key(key).map_err(|why| bad(&format!("{table}.\"{key}\""), why))?;
        if !grasp_ok(grasp) {
            return Err(bad(
                &format!("{table}.\"{key}\""),
                format!("no grasp {grasp} in the scene {}", inputs.setup.scene.source),
            ));
        }
    }
    for (key, grasp) in &spec.best {
        if !grasp_ok(*grasp) {
            return Err(bad(
                &format!("best.\"{key}\""),
                format!("no grasp {grasp} in the scene {}", inputs.setup.scene.source),
            ));
        }
    }
    let joints = inputs.setup.chain.joint_names();
    for j in spec.rel_rms_tau_joint.keys() {
        if !joints.contains(&j.as_str()) {
            return Err(bad(
                &format!("rel_rms_tau_joint.{j}"),
                format!("no joint '{j}' in the chain (joints: {})", joints.join(", ")),
            ));
        }
    }
    Ok(())
}

/// The gates that name a run or task outside this run set, as `table."key"`.
#[must_use]
pub fn not_applied(spec: &ChecksSpec, inputs: &Inputs) -> Vec<String> {
    let in_set = |task: &str, grasp: Option<usize>| {
        inputs.tasks.iter().any(|t| t.name == task) && grasp.is_none_or(|g| inputs.grasps.iter().any(|x| x.number == g))
    };
    let mut out = Vec::new();
    let runs = spec.simulated_expect.keys().map(|k| ("simulated_expect", k));
    for (table, key) in runs.chain(spec.analytic_expect.keys().map(|k| ("analytic_expect", k))) {
        if let Ok((task, grasp)) = run_key(key) {
            if !in_set(task, Some(grasp)) {
                out.push(format!("{table}.\"{key}\""));
            }
        }
    }
    for key in spec.best.keys() {
        let task = key.split(':').next().unwrap_or("");
        // A best-grasp gate compares the whole task's grasps: it needs all of the scene's.
        if !in_set(task, None) || inputs.grasps.len() != inputs.setup.scene.grasps.len() {
            out.push(format!("best.\"{key}\""));
        }
    }
    out
}

fn num(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x).map_or_else(|| serde_json::Value::String(format!("{x}")), serde_json::Value::Number)
}

/// A status gate: the run's expected status if it is named, else the allowed ones; `(limit, passed)`.
fn status_gate(status: &str, expect: Option<&String>, allowed: Option<&Vec<String>>) -> Option<(String, bool)> {
    match (expect, allowed) {
        (Some(want), _) => Some((format!("== {want}"), status == want)),
        (None, Some(allowed)) => Some((format!("in [{}]", allowed.join(", ")), allowed.iter().any(|a| a == status))),
        (None, None) => None,
    }
}

/// Evaluate `spec` on the analytic `outcomes` and, for a sweep, the simulated `sims` (in pair order).
#[must_use]
pub fn evaluate(
    spec: &ChecksSpec,
    command: &str,
    source: &str,
    inputs: &Inputs,
    outcomes: &[TaskOutcome],
    sims: Option<&[SimSummary]>,
) -> GateReport {
    let mut gates = Vec::new();
    let mut push = |run: &str, figure: String, value: serde_json::Value, limit: String, passed: bool| {
        gates.push(Gate { run: run.to_string(), figure, value, limit, passed });
    };
    let joints = inputs.setup.chain.joint_names();
    let mut sim_iter = sims.map(|s| s.iter());
    for o in outcomes {
        for r in &o.runs {
            let run = format!("{}:{}", o.task.name, r.grasp);
            // Analytic statuses.
            if let Some((limit, passed)) =
                status_gate(r.status.label(), spec.analytic_expect.get(&run), spec.analytic_allowed.as_ref())
            {
                push(&run, "analytic_status".into(), r.status.label().into(), limit, passed);
            }
            if let (RunStatus::Ok, Some(m)) = (&r.status, &r.metrics) {
                if let Some(min) = spec.min_limit_margin {
                    push(
                        &run,
                        "min_limit_margin".into(),
                        num(m.min_limit_margin),
                        format!(">= {min}"),
                        m.min_limit_margin >= min,
                    );
                }
                if let (Some(min), Some(g)) = (spec.min_grip_margin, m.grip_margin) {
                    push(&run, "min_grip_margin".into(), num(g), format!(">= {min}"), g >= min);
                }
            }
            // Simulated against analytic.
            let Some(s) = sim_iter.as_mut().and_then(Iterator::next) else { continue };
            if let Some((limit, passed)) =
                status_gate(s.status.label(), spec.simulated_expect.get(&run), spec.simulated_allowed.as_ref())
            {
                push(&run, "simulated_status".into(), s.status.label().into(), limit, passed);
            }
            if s.status != SimStatus::Ok {
                continue;
            }
            let mut at_most = |figure: String, value: f64, limit: Option<f64>| {
                if let Some(limit) = limit {
                    // NaN (a figure not computed for this grasp model) is not a pass.
                    push(&run, figure, num(value), format!("<= {limit}"), value <= limit);
                }
            };
            for (j, name) in joints.iter().enumerate() {
                let limit = spec.rel_rms_tau_joint.get(*name).copied().or(spec.rel_rms_tau);
                if let Some(&v) = s.rel_rms_tau_diff.get(j) {
                    at_most(format!("rel_rms_tau[{name}]"), v, limit);
                }
            }
            at_most("max_tracking_error".into(), s.max_tracking_error, spec.max_tracking_error);
            at_most("replay_rms".into(), s.replay_rms, spec.replay_rms);
            at_most("max_object_error".into(), s.max_object_error, spec.max_object_error);
            at_most("final_object_error".into(), s.final_object_error, spec.final_object_error);
            if let Some(slip) = s.max_slip_mm {
                at_most("max_slip_mm".into(), slip, spec.max_slip_mm);
            }
        }
        // A best-grasp gate compares the whole task's grasps: it needs all of the scene's.
        let whole_task = inputs.grasps.len() == inputs.setup.scene.grasps.len();
        for (objective, best) in
            [("tov", o.selection.best_tov), ("tme", o.selection.best_tme), ("tem", o.selection.best_tem)]
        {
            if let Some(want) = spec.best.get(&format!("{}:{objective}", o.task.name)).filter(|_| whole_task) {
                let value = best.map_or(serde_json::Value::Null, |b| serde_json::Value::from(b as u64));
                push(&o.task.name, format!("best_{objective}"), value, format!("== {want}"), best == Some(*want));
            }
        }
    }
    let failures = gates.iter().filter(|g| !g.passed).count();
    GateReport {
        command: command.to_string(),
        source: source.to_string(),
        tests: gates.len(),
        failures,
        not_applied: not_applied(spec, inputs),
        gates,
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}

/// The report as JUnit XML, as CI systems read it: one `testsuite` for the
/// command, one `testcase` per run and gate (`classname` the run, `name` the
/// figure), a `failure` with the value and limit where a gate fails. No times,
/// so the file is deterministic.
#[must_use]
pub fn junit_xml(r: &GateReport) -> String {
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(&format!(
        "<testsuites name=\"postgrasp\" tests=\"{}\" failures=\"{}\" errors=\"0\">\n",
        r.tests, r.failures
    ));
    s.push_str(&format!(
        "  <testsuite name=\"postgrasp {} checks\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"0\">\n",
        escape(&r.command),
        r.tests,
        r.failures
    ));
    s.push_str(&format!(
        "    <properties>\n      <property name=\"source\" value=\"{}\"/>\n    </properties>\n",
        escape(&r.source)
    ));
    for g in &r.gates {
        let case = format!("    <testcase classname=\"{}\" name=\"{}\"", escape(&g.run), escape(&g.figure));
        if g.passed {
            s.push_str(&case);
            s.push_str("/>\n");
        } else {
            let msg = format!("{} = {}, limit {}", g.figure, g.value, g.limit);
            s.push_str(&format!(
                "{case}>\n      <failure message=\"{}\" type=\"gate\">{}</failure>\n    </testcase>\n",
                escape(&msg),
                escape(&g.line())
            ));
        }
    }
    s.push_str("  </testsuite>\n</testsuites>\n");
    s
}
