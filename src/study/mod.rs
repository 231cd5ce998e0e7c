//! The studies above the pipeline, in one shape: a request (everything that
//! decides the outputs, what every shard of a split shares), its units,
//! [`Study::prepare`], [`Study::evaluate`] of some units and [`Study::finish`]
//! from every unit's result. [`run`] is the one sequence every study goes
//! through (output folder, progress, interruption, a shard file or the
//! outputs), and [`merge`] the one way back from shard files (one per
//! [`Shard`], format [`SHARD_FORMAT`]).
//!
//! | study | units | shards |
//! |---|---|---|
//! | [`Evaluation`] (`evaluate`) | (task, grasp) runs | no |
//! | [`Sweep`] (`sweep`) | (task, grasp) runs, analytic and simulated | yes |
//! | [`Simulation`] (`simulate`) | one run | no |
//! | [`Comparison`] (`pareto`) | the candidates of one task | yes |
//! | [`Robustness`] (`robust`, its claims) | scene variants | yes |
//!
//! Two smaller jobs live here too, as plain functions: the reach scan
//! ([`scan_reach`]) and a table of joint states through the dynamics
//! ([`write_dynamics`]).

pub(crate) mod dynamics;
pub(crate) mod evaluate;
pub(crate) mod pareto;
pub(crate) mod reach;
pub(crate) mod robust;
pub(crate) mod shard;
pub(crate) mod simulate;
pub(crate) mod sweep;

use std::path::{Path, PathBuf};

use serde::{de::DeserializeOwned, Deserialize, Serialize};

pub use dynamics::{check_output_dir, write_dynamics, BaxterArm, ChainSpec, DynamicsOptions, PayloadBox};
pub use evaluate::{EvaluateRequest, Evaluation};
pub use pareto::{Comparison, ParetoRequest};
pub use reach::{reach_table, scan_reach, ReachCell, ReachOptions};
pub use robust::{RobustRequest, Robustness};
pub use shard::{read_verified, Shard, FORMAT as SHARD_FORMAT};
pub use simulate::{SimOutputs, SimulateRequest, Simulated, Simulation};
pub use sweep::{Sweep, SweepRequest, SweepUnit};

use crate::error::{BadInput, Failure, Interrupted, StudyResult};
use crate::export::plots::Figure;
use crate::output::{prepare_out_dir, write_bytes};
use crate::pipeline::{interrupt, InputSpec, Inputs};
use crate::planning::{GraspModel, GraspSelection, Limits};

/// Where a study says what it did: the terminal, or nothing (`--quiet`, the
/// Python package).
#[derive(Clone, Copy, Debug)]
pub struct Console {
    quiet: bool,
}

impl Console {
    /// A console that prints unless `quiet`.
    #[must_use]
    pub fn new(quiet: bool) -> Console {
        Console { quiet }
    }

    /// Whether it prints nothing but errors.
    #[must_use]
    pub fn quiet(&self) -> bool {
        self.quiet
    }

    /// Print `text` on stdout (nothing when quiet).
    pub fn say(&self, text: &str) {
        if !self.quiet {
            print!("{text}");
        }
    }

    /// A progress bar counting `total` steps (hidden when quiet).
    #[must_use]
    pub fn bar(&self, total: u64, what: &str) -> indicatif::ProgressBar {
        if self.quiet {
            return indicatif::ProgressBar::hidden();
        }
        let pb = indicatif::ProgressBar::new(total);
        if let Ok(style) = indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} runs ({elapsed})") {
            pb.set_style(style.progress_chars("=> "));
        }
        pb.set_message(what.to_string());
        pb
    }
}

/// One study: prepared from its request, evaluated unit by unit (all at once,
/// or one shard's slice), finished from every unit's result.
pub trait Study: Sized {
    /// Its command's name, as shard files and [`merge`] know it.
    const NAME: &'static str;
    /// What its units are called in a shard's line (`runs`, `candidates`, `units`).
    const UNITS: &'static str;
    /// Whether each unit writes its own files as it finishes (waypoints,
    /// recordings). A signal that arrives after the last unit then changes
    /// nothing: the runs decide what the outputs say. A study whose units
    /// write nothing stops instead, with nothing written.
    const WRITES_PER_UNIT: bool;
    /// Everything that decides its outputs.
    type Request: Serialize + DeserializeOwned;
    /// One unit's result, as a shard file keeps it.
    type Result: Serialize + DeserializeOwned;
    /// What [`Study::finish`] gives back besides its files.
    type Output;

    /// Load and check everything `request` names, before any output is made.
    fn prepare(request: &Self::Request) -> StudyResult<Self>;
    /// Its request and the inputs loaded from it.
    fn prepared(&self) -> &Prepared<Self::Request>;
    /// How many units it has.
    fn unit_count(&self) -> usize;
    /// The folders of a whole run's output (`report` becomes `shards` in a shard's).
    fn folders(&self) -> Vec<&'static str>;
    /// The progress bar's length for `selected` units, and its message.
    fn progress(&self, selected: usize) -> (u64, &'static str);
    /// What it says when a signal stops it before its outputs (or `shard`'s file) are written.
    fn stopped(&self, shard: Option<Shard>) -> String;
    /// The results of the units `selected` (indices, ascending), in that order;
    /// `progress` is called once per step of [`Study::progress`].
    fn evaluate(&self, selected: &[usize], out: &Path, progress: &(dyn Fn() + Sync)) -> StudyResult<Vec<Self::Result>>;
    /// A shard's results as its file keeps them (a sweep lists the files each run wrote).
    fn for_shard(
        &self,
        _selected: &[usize],
        results: Vec<Self::Result>,
        _out: &Path,
    ) -> StudyResult<Vec<Self::Result>> {
        Ok(results)
    }
    /// Before a merge finishes: take what the shards wrote beside their files (a sweep's per-run files).
    fn adopt(&self, _results: &[Self::Result], _sources: &[PathBuf], _out: &Path) -> StudyResult<()> {
        Ok(())
    }
    /// The outputs from every unit's result, in unit order.
    fn finish(&self, results: Vec<Self::Result>, out: &Path, console: &Console) -> StudyResult<Self::Output>;
}

/// Run a prepared study into `out`: every unit, or `shard`'s slice written as
/// a shard file for [`merge`]. `None` for a shard, else what it finished with.
pub fn run<S: Study>(study: &S, out: &Path, shard: Option<Shard>, console: &Console) -> StudyResult<Option<S::Output>> {
    let mut folders = study.folders();
    if shard.is_some() {
        match folders.iter_mut().find(|f| **f == "report") {
            Some(f) => *f = "shards",
            None => folders.push("shards"),
        }
    }
    let _lock = prepare_out_dir(out, &folders)?;
    let count = study.unit_count();
    let selected: Vec<usize> = shard.map_or_else(|| (0..count).collect(), |s| s.select(count));
    let (total, what) = study.progress(selected.len());
    let pb = console.bar(total, what);
    let results = study.evaluate(&selected, out, &|| pb.inc(1));
    pb.finish_and_clear();
    let results = results.map_err(|e| match e {
        Failure::Input(crate::error::Error::Interrupted) => Interrupted(study.stopped(shard)).into(),
        e => e,
    })?;
    interrupt::test_point("runs_done");
    if interrupt::requested() && (shard.is_some() || !S::WRITES_PER_UNIT) {
        return Err(Interrupted(study.stopped(shard)).into());
    }
    let Some(s) = shard else {
        return study.finish(results, out, console).map(Some);
    };
    let results = study.for_shard(&selected, results, out)?;
    let path = shard::save(
        out,
        S::NAME,
        &study.prepared().request,
        study.prepared().digests.clone(),
        s,
        count,
        selected.iter().copied().zip(results).collect(),
    )?;
    console.say(&format!(
        "shard {}/{}: {} of {count} {}; wrote {}\n",
        s.k,
        s.n,
        selected.len(),
        S::UNITS,
        path.display()
    ));
    Ok(None)
}

/// `postgrasp merge`: the shard files of one split (files, or folders whose
/// `shards/` or themselves hold them) combined into exactly the outputs one
/// machine would have written; the study is read from the files.
pub fn merge(paths: &[PathBuf], out: &Path, console: &Console) -> StudyResult<()> {
    let files = shard::shard_paths(paths)?;
    let names: Vec<String> = files.iter().map(|f| shard::command_of(f)).collect::<StudyResult<_>>()?;
    let name = &names[0];
    if let Some((f, c)) = files.iter().zip(&names).find(|(_, c)| *c != name) {
        return Err(BadInput(format!("{} holds a {c} shard, {} a {name} one", f.display(), files[0].display())).into());
    }
    match name.as_str() {
        Robustness::NAME => merge_as::<Robustness>(&files, out, console),
        Comparison::NAME => merge_as::<Comparison>(&files, out, console),
        Sweep::NAME => merge_as::<Sweep>(&files, out, console),
        other => Err(BadInput(format!("{}: shards of an unknown command '{other}'", files[0].display())).into()),
    }
}

fn merge_as<S: Study>(files: &[PathBuf], out: &Path, console: &Console) -> StudyResult<()> {
    let merged = shard::read_split::<S::Result>(files)?;
    let request: S::Request = shard::decode(&merged.request)?;
    let study = S::prepare(&request)?;
    shard::check_inputs(&merged.inputs, &study.prepared().digests)?;
    if merged.results.len() != study.unit_count() {
        return Err(BadInput(format!(
            "the shards hold {} {}, these inputs give {}: they were run on other inputs",
            merged.results.len(),
            S::UNITS,
            study.unit_count()
        ))
        .into());
    }
    let _lock = prepare_out_dir(out, &study.folders())?;
    study.adopt(&merged.results, &merged.sources, out)?;
    study.finish(merged.results, out, console).map(|_| ())
}

/// A study's request, the inputs it names, loaded and checked, and the digest
/// of every file they came from (which a shard carries).
pub struct Prepared<R> {
    /// What decides the outputs.
    pub request: R,
    /// The loaded inputs.
    pub inputs: Inputs,
    /// Every input file's name and digest.
    pub digests: Vec<(String, u64)>,
}

impl<R: Clone> Prepared<R> {
    /// `request` with the inputs of its `runs` loaded (and the `extra` files' digests).
    pub fn load(request: &R, runs: &RunSet, extra: Vec<(String, String)>) -> StudyResult<Prepared<R>> {
        let inputs = runs.inputs()?;
        let digests = input_digests(&inputs, &runs.selection()?, extra)?;
        Ok(Prepared { request: request.clone(), inputs, digests })
    }
}

/// The scene, tasks and grasps a study runs, as the user named them: the
/// serialisable part of an [`InputSpec`] that every study's request holds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunSet {
    /// Scene file (`None`: the embedded paper scene).
    pub scene: Option<PathBuf>,
    /// Task files (empty: the embedded paper tasks).
    pub tasks: Vec<PathBuf>,
    /// The grasps, as `--grasps` takes them (`paper`, `paper:1,4`, `dense:..`, a file).
    pub grasps: String,
    /// Override of the scene's gravity.
    pub gravity: Option<bool>,
    /// Override of the scene's grasp model.
    pub grasp_model: Option<GraspModel>,
    /// `--allow-large`.
    pub allow_large: bool,
}

impl RunSet {
    /// The grasps as a selection.
    pub fn selection(&self) -> Result<GraspSelection, BadInput> {
        self.grasps.parse().map_err(|e: String| BadInput(format!("--grasps: {e}")))
    }

    /// The size bounds it runs under.
    #[must_use]
    pub fn limits(&self) -> Limits {
        Limits { allow_large: self.allow_large, ..Limits::default() }
    }

    /// Load and check its inputs.
    pub fn inputs(&self) -> StudyResult<Inputs> {
        let spec = InputSpec {
            scene: self.scene.clone(),
            tasks: self.tasks.clone(),
            grasps: self.selection()?,
            gravity: self.gravity,
            grasp_model: self.grasp_model,
            limits: self.limits(),
        };
        Inputs::load(&spec)
    }
}

/// Write a figure as `<dir>/<stem>.svg` and `<dir>/<stem>.png`.
pub(crate) fn write_figure(dir: &Path, stem: &str, fig: &Figure) -> StudyResult<()> {
    write_bytes(&dir.join(format!("{stem}.svg")), fig.svg.as_bytes())?;
    write_bytes(&dir.join(format!("{stem}.png")), &fig.png)?;
    Ok(())
}

/// A figure, or the error that it could not be drawn, naming it.
pub(crate) fn drawn(what: &str, fig: Result<Figure, String>) -> StudyResult<Figure> {
    fig.map_err(|e| Failure::Internal(format!("drawing {what}: {e}")))
}

/// Pretty JSON of a report, newline-terminated.
pub(crate) fn pretty<T: Serialize>(x: &T) -> StudyResult<String> {
    crate::export::json::to_pretty(x).map_err(|e| Failure::Internal(format!("encoding JSON: {e}")))
}

/// The digests of every file the inputs were read from: the scene, the tasks,
/// the candidate file of `selection`, the `extra` files (name, text) and the
/// URDF; a shard carries them so `merge` refuses shards of other inputs.
fn input_digests(
    inputs: &Inputs,
    selection: &GraspSelection,
    extra: Vec<(String, String)>,
) -> StudyResult<Vec<(String, u64)>> {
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
    let mut digests = shard::input_digests(&named);
    digests.push(inputs.setup.urdf_digest.clone());
    Ok(digests)
}

/// The grip objective needs the scene's grip model (`[gripper]` force and friction).
fn check_grip_objective(objectives: &[crate::metrics::objective::Objective], inputs: &Inputs) -> Result<(), BadInput> {
    let grip = objectives.contains(&crate::metrics::objective::Objective::Grip);
    if grip && inputs.setup.scene.gripper.grip().is_none() {
        let names = objectives.iter().map(|o| o.name()).collect::<Vec<_>>().join(",");
        return Err(BadInput(format!(
            "--objectives {names}: the grip objective needs [gripper] force and friction in the scene {}",
            inputs.setup.scene.source
        )));
    }
    Ok(())
}

/// Where `--check` takes its gates from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GateSource {
    /// The scene's `[checks]`.
    Scene,
    /// A `--checks FILE` with a `[checks]` table.
    File(PathBuf),
}

/// Gates validated against a run set, and the file they came from.
pub(crate) type Gates = (crate::planning::checks::ChecksSpec, String);

/// The gates of `source` for `inputs`, validated against the run set before
/// anything runs; none at all is bad input (`--check` with nothing to check).
fn gate_spec(source: &GateSource, inputs: &Inputs) -> Result<Gates, BadInput> {
    let (spec, name) = match source {
        GateSource::Scene => (inputs.setup.scene.checks.clone(), inputs.setup.scene.source.clone()),
        GateSource::File(p) => (crate::planning::checks::ChecksSpec::from_file(p)?, p.display().to_string()),
    };
    if spec.is_empty() {
        return Err(BadInput(format!(
            "--check: {name} has no [checks] gates (docs/checks.md#regression-gates-for-your-own-setup)"
        )));
    }
    crate::gates::validate(&spec, inputs, &name)?;
    Ok((spec, name))
}

/// Write `report/checks.json` and `report/junit.xml`, print one line per
/// failed gate, and fail (exit 1) when any did.
fn finish_gates(report: &crate::gates::GateReport, out: &Path, console: &Console) -> StudyResult<()> {
    let dir = out.join("report");
    write_bytes(&dir.join("checks.json"), pretty(report)?.as_bytes())?;
    write_bytes(&dir.join("junit.xml"), crate::gates::junit_xml(report).as_bytes())?;
    for g in report.gates.iter().filter(|g| !g.passed) {
        eprintln!("postgrasp: check failed: {}", g.line());
    }
    if !report.not_applied.is_empty() {
        console.say(&format!(
            "checks: {} gates name runs outside this run set: {}\n",
            report.not_applied.len(),
            report.not_applied.join(", ")
        ));
    }
    console.say(&format!(
        "checks ({}): {} of {} gates hold; wrote {}\n",
        report.source,
        report.tests - report.failures,
        report.tests,
        dir.join("junit.xml").display()
    ));
    if report.failures > 0 {
        return Err(crate::error::GatesFailed(format!(
            "{} of {} checks failed (report/checks.json lists every gate)",
            report.failures, report.tests
        ))
        .into());
    }
    Ok(())
}
