//! `[checks]`: regression gates on a run set's results, from the scene or a
//! `--checks FILE` with the same keys. Every key is optional; with none,
//! nothing is checked and a run's outcome is unchanged. Limits are maxima
//! (`min_*` keys are minima); run keys are `"<task>:<grasp>"`.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::error::BadInput;

/// The gates, as read and validated (finite, non-negative numbers; known statuses).
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ChecksSpec {
    /// Simulated against analytic, on every simulated run whose status is `ok`:
    /// the largest relative RMS of τ − τ_ff over the joints.
    pub rel_rms_tau: Option<f64>,
    /// The same per joint, by the chain's joint names (overrides `rel_rms_tau` for that joint).
    #[serde(default)]
    pub rel_rms_tau_joint: BTreeMap<String, f64>,
    /// Largest joint tracking error (rad).
    pub max_tracking_error: Option<f64>,
    /// Largest RMS replay residual (N·m; not computed for a friction grasp).
    pub replay_rms: Option<f64>,
    /// Largest distance of the object from its planned path (m).
    pub max_object_error: Option<f64>,
    /// Largest distance of the object from its place target at the end (m).
    pub final_object_error: Option<f64>,
    /// Largest slip of the object in the hand (mm; friction grasp).
    pub max_slip_mm: Option<f64>,
    /// Simulated statuses allowed for every run not named in `simulated_expect`.
    pub simulated_allowed: Option<Vec<String>>,
    /// The simulated status of named runs.
    #[serde(default)]
    pub simulated_expect: BTreeMap<String, String>,
    /// Analytic statuses allowed for every run not named in `analytic_expect`.
    pub analytic_allowed: Option<Vec<String>>,
    /// The analytic status of named runs.
    #[serde(default)]
    pub analytic_expect: BTreeMap<String, String>,
    /// Smallest grip margin of every analytic `ok` run that has one.
    pub min_grip_margin: Option<f64>,
    /// Smallest joint-limit margin of every analytic `ok` run (rad).
    pub min_limit_margin: Option<f64>,
    /// The best grasp per task and objective: `"<task>:tov|tme|tem" = <grasp>`.
    #[serde(default)]
    pub best: BTreeMap<String, usize>,
}

/// Analytic statuses a gate may name.
pub const ANALYTIC_STATUSES: [&str; 4] = ["ok", "ik_failed", "joint_limit", "interrupted"];
/// Simulated statuses a gate may name.
pub const SIMULATED_STATUSES: [&str; 8] =
    ["ok", "ik_failed", "saturated", "diverged", "misplaced", "slipped", "dropped", "interrupted"];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ChecksFile {
    checks: ChecksSpec,
}

impl ChecksSpec {
    /// Whether any gate is set.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        *self == ChecksSpec::default()
    }

    /// Read a `--checks FILE`: a TOML file with a `[checks]` table.
    pub fn from_file(path: &Path) -> Result<ChecksSpec, BadInput> {
        let text = crate::input::read_text_bounded(path, crate::input::MAX_TEXT_FILE_BYTES, false)
            .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
        let f: ChecksFile = toml::from_str(&text).map_err(|e| BadInput(format!("{}: {e}", path.display())))?;
        f.checks.validate(&path.display().to_string())?;
        Ok(f.checks)
    }

    /// Check every value: limits finite and ≥ 0, statuses known, objective names known.
    pub fn validate(&self, source: &str) -> Result<(), BadInput> {
        let bad = |key: &str, why: String| BadInput(format!("{source}: checks.{key}: {why}"));
        let limits = [
            ("rel_rms_tau", self.rel_rms_tau),
            ("max_tracking_error", self.max_tracking_error),
            ("replay_rms", self.replay_rms),
            ("max_object_error", self.max_object_error),
            ("final_object_error", self.final_object_error),
            ("max_slip_mm", self.max_slip_mm),
            ("min_grip_margin", self.min_grip_margin),
            ("min_limit_margin", self.min_limit_margin),
        ];
        let joint_limits = self.rel_rms_tau_joint.iter().map(|(j, v)| (format!("rel_rms_tau_joint.{j}"), Some(*v)));
        for (key, value) in limits.iter().map(|(k, v)| ((*k).to_string(), *v)).chain(joint_limits) {
            if let Some(v) = value {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(bad(&key, format!("must be a finite number >= 0, got {v:?}")));
                }
            }
        }
        let statuses = |key: &str, list: &[&str], known: &[&str]| -> Result<(), BadInput> {
            for s in list {
                if !known.contains(s) {
                    return Err(bad(key, format!("unknown status '{s}' (one of {})", known.join(", "))));
                }
            }
            Ok(())
        };
        fn strs(v: &Option<Vec<String>>) -> Vec<&str> {
            v.iter().flatten().map(String::as_str).collect()
        }
        statuses("simulated_allowed", &strs(&self.simulated_allowed), &SIMULATED_STATUSES)?;
        statuses("analytic_allowed", &strs(&self.analytic_allowed), &ANALYTIC_STATUSES)?;
        for (run, s) in &self.simulated_expect {
            statuses(&format!("simulated_expect.\"{run}\""), &[s.as_str()], &SIMULATED_STATUSES)?;
        }
        for (run, s) in &self.analytic_expect {
            statuses(&format!("analytic_expect.\"{run}\""), &[s.as_str()], &ANALYTIC_STATUSES)?;
        }
        let runs = self.simulated_expect.keys().map(|k| ("simulated_expect", k));
        for (table, run) in runs.chain(self.analytic_expect.keys().map(|k| ("analytic_expect", k))) {
            run_key(run).map_err(|why| bad(&format!("{table}.\"{run}\""), why))?;
        }
        for key in self.best.keys() {
            let (_, objective) = key
                .split_once(':')
                .ok_or_else(|| bad(&format!("best.\"{key}\""), "expected \"<task>:tov|tme|tem\"".into()))?;
            if !["tov", "tme", "tem"].contains(&objective) {
                return Err(bad(
                    &format!("best.\"{key}\""),
                    format!("unknown objective '{objective}' (tov, tme, tem)"),
                ));
            }
        }
        Ok(())
    }
}

/// A run key `"<task>:<grasp>"` split into the task's name and the grasp number.
pub fn run_key(key: &str) -> Result<(&str, usize), String> {
    let (task, grasp) =
        key.split_once(':').ok_or_else(|| "expected \"<task>:<grasp>\", e.g. \"task1:4\"".to_string())?;
    let grasp = grasp.parse::<usize>().map_err(|_| format!("'{grasp}' is not a grasp number"))?;
    Ok((task, grasp))
}
