//! One thin function per subcommand: validated options in, one pipeline call,
//! one exporter per format out. Free of clap (that is `cli.rs`).

pub mod dynamics;
pub mod evaluate;
pub mod merge;
pub mod pareto;
pub mod reach;
pub mod robust;
pub mod simulate;
pub mod sweep;

use std::path::Path;

use crate::export::plots::Figure;
use crate::output::{write_bytes, WriteError};

/// A terminal progress bar counting `total` runs (hidden when `hidden`).
#[must_use]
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

/// Write a figure as `<dir>/<stem>.svg` and `<dir>/<stem>.png`.
pub fn write_figure(dir: &Path, stem: &str, fig: &Figure) -> Result<(), WriteError> {
    write_bytes(&dir.join(format!("{stem}.svg")), fig.svg.as_bytes())?;
    write_bytes(&dir.join(format!("{stem}.png")), &fig.png)
}

/// Where `--check` takes its gates from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GateSource {
    /// The scene's `[checks]`.
    Scene,
    /// A `--checks FILE` with a `[checks]` table.
    File(std::path::PathBuf),
}

/// The gates of `source` for `inputs`, validated against the run set before
/// anything runs; none at all is bad input (`--check` with nothing to check).
pub fn gate_spec(
    source: &GateSource,
    inputs: &crate::pipeline::Inputs,
) -> Result<(crate::planning::checks::ChecksSpec, String), crate::error::BadInput> {
    let (spec, name) = match source {
        GateSource::Scene => (inputs.setup.scene.checks.clone(), inputs.setup.scene.source.clone()),
        GateSource::File(p) => (crate::planning::checks::ChecksSpec::from_file(p)?, p.display().to_string()),
    };
    if spec.is_empty() {
        return Err(crate::error::BadInput(format!(
            "--check: {name} has no [checks] gates (docs/checks.md#regression-gates-for-your-own-setup)"
        )));
    }
    crate::gates::validate(&spec, inputs, &name)?;
    Ok((spec, name))
}

/// Write `report/checks.json` and `report/junit.xml`, print one line per
/// failed gate, and fail (exit 1) when any did.
pub fn finish_gates(report: &crate::gates::GateReport, out: &Path, quiet: bool) -> anyhow::Result<()> {
    let dir = out.join("report");
    let json = serde_json::to_string_pretty(report)? + "\n";
    write_bytes(&dir.join("checks.json"), json.as_bytes())?;
    write_bytes(&dir.join("junit.xml"), crate::gates::junit_xml(report).as_bytes())?;
    for g in report.gates.iter().filter(|g| !g.passed) {
        eprintln!("postgrasp: check failed: {}", g.line());
    }
    if !report.not_applied.is_empty() && !quiet {
        println!(
            "checks: {} gates name runs outside this run set: {}",
            report.not_applied.len(),
            report.not_applied.join(", ")
        );
    }
    if !quiet {
        println!(
            "checks ({}): {} of {} gates hold; wrote {}",
            report.source,
            report.tests - report.failures,
            report.tests,
            dir.join("junit.xml").display()
        );
    }
    if report.failures > 0 {
        anyhow::bail!(crate::error::GatesFailed(format!(
            "{} of {} checks failed (report/checks.json lists every gate)",
            report.failures, report.tests
        )));
    }
    Ok(())
}

/// A library result whose [`crate::error::Error::Interrupted`] becomes the
/// command's interruption (exit 130) with `message` (what was written).
pub(crate) fn or_stopped<T>(r: Result<T, crate::error::Error>, message: &str) -> anyhow::Result<T> {
    r.map_err(|e| match e {
        crate::error::Error::Interrupted => crate::error::Interrupted(message.to_string()).into(),
        e => e.into(),
    })
}

/// The digests of every file the inputs were read from: the scene, the tasks,
/// the candidate file of `selection`, the `extra` files (name, text) and the
/// URDF; a shard carries them so `merge` refuses shards of other inputs.
pub(crate) fn input_digests(
    inputs: &crate::pipeline::Inputs,
    selection: &crate::planning::GraspSelection,
    extra: Vec<(String, String)>,
) -> anyhow::Result<Vec<(String, u64)>> {
    let mut texts = vec![(inputs.setup.scene.source.clone(), inputs.setup.scene.source_text.clone())];
    texts.extend(inputs.tasks.iter().map(|t| (t.source.clone(), t.source_text.clone())));
    // A path task's motion is its file's.
    texts.extend(inputs.tasks.iter().filter_map(|t| t.path.as_ref().map(|p| (p.file.clone(), p.text.clone()))));
    if let crate::planning::GraspSource::File(p) = &selection.source {
        let text = crate::planning::candidates::read_candidate_text(p, &inputs.limits)?;
        texts.push((p.display().to_string(), text));
    }
    texts.extend(extra);
    let named: Vec<(String, &str)> = texts.iter().map(|(n, t)| (n.clone(), t.as_str())).collect();
    let mut digests = crate::pipeline::shard::input_digests(&named);
    digests.push(inputs.setup.urdf_digest.clone());
    Ok(digests)
}

/// The grip objective needs the scene's grip model (`[gripper]` force and friction).
pub(crate) fn check_grip_objective(
    objectives: &[crate::metrics::selection::Objective],
    inputs: &crate::pipeline::Inputs,
) -> Result<(), crate::error::BadInput> {
    if objectives.contains(&crate::metrics::selection::Objective::Grip) && inputs.setup.scene.gripper.grip().is_none() {
        let names = objectives.iter().map(|o| o.name()).collect::<Vec<_>>().join(",");
        return Err(crate::error::BadInput(format!(
            "--objectives {names}: the grip objective needs [gripper] force and friction in the scene {}",
            inputs.setup.scene.source
        )));
    }
    Ok(())
}
