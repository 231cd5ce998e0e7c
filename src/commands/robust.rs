//! `postgrasp robust`: grasp choice under an uncertain scene
//! ([`crate::pipeline::robust`]): every grasp of every task on the nominal
//! scene, one-at-a-time variants and a scrambled Sobol design over `--vary`;
//! per task `report/robust_<task>.json|csv` and two figures; with `--claims`,
//! how often each claim holds (`report/robust_claims.json|csv`). With
//! `--shard K/N` only the K-th slice of the units, written as a shard file for
//! `postgrasp merge`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::commands::{progress_bar, write_figure};
use crate::error::{BadInput, Interrupted};
use crate::export::{csv, json, plots};
use crate::kinematics::ik::Integrator;
use crate::metrics::selection::{check_weights, Objective};
use crate::output::{prepare_out_dir, write_atomic, write_bytes};
use crate::pipeline::claims::{claims_report, Claim, ClaimsFile};
use crate::pipeline::robust::{
    evaluate_units, robust_report, units, Feasibility, RobustReport, StudyContext, Unit, UnitResult,
};
use crate::pipeline::shard::{self, Shard};
use crate::pipeline::{interrupt, InputSpec, Inputs};
use crate::planning::variation::{parse_vary, Vary};
use crate::planning::{Grasp, GraspSelection, Limits};

/// Everything that decides `robust`'s outputs (what every shard of a split shares).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobustRequest {
    /// Scene file (`None`: the embedded paper scene).
    pub scene: Option<PathBuf>,
    /// Task files (empty: the embedded paper tasks).
    pub tasks: Vec<PathBuf>,
    /// `--grasps` as given.
    pub grasps: String,
    /// Design samples.
    pub samples: usize,
    /// Design seed.
    pub seed: u32,
    /// `--vary` as given.
    pub vary: String,
    /// The objectives compared.
    pub objectives: Vec<Objective>,
    /// Their weights (`None`: all 1).
    pub weights: Option<Vec<f64>>,
    /// Which checks make a grasp infeasible.
    pub feasibility: Feasibility,
    /// Override of the scene's integrator (default: taylor, for screening).
    pub integrator: Option<Integrator>,
    /// A claims file.
    pub claims: Option<PathBuf>,
    /// `--allow-large`.
    pub allow_large: bool,
}

/// `robust`'s options.
#[derive(Clone, Debug)]
pub struct RobustOptions {
    /// What decides the outputs.
    pub request: RobustRequest,
    /// Output directory.
    pub out: PathBuf,
    /// Print nothing but errors.
    pub quiet: bool,
    /// Run only this slice and write a shard file.
    pub shard: Option<Shard>,
}

/// A study ready to run: inputs, candidates, units, and the digests of every input file.
pub struct Study {
    request: RobustRequest,
    inputs: Inputs,
    vary: Vec<Vary>,
    units: Vec<Unit>,
    weights: Vec<f64>,
    claims: Option<(String, Vec<Claim>)>,
    /// Input files and their digests.
    pub digests: Vec<(String, u64)>,
}

fn read_text(p: &Path) -> Result<String, BadInput> {
    crate::input::read_text_bounded(p, crate::input::MAX_TEXT_FILE_BYTES, false)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", p.display())))
}

/// Load and check everything a request names.
pub fn prepare(request: &RobustRequest) -> anyhow::Result<Study> {
    let limits = Limits { allow_large: request.allow_large, ..Limits::default() };
    let selection: GraspSelection = request.grasps.parse().map_err(|e: String| BadInput(format!("--grasps: {e}")))?;
    let spec = InputSpec {
        scene: request.scene.clone(),
        tasks: request.tasks.clone(),
        grasps: selection.clone(),
        gravity: None,
        grasp_model: None,
        limits,
    };
    let mut inputs = Inputs::load(&spec)?;
    inputs.setup.scene.ik.integrator = request.integrator.unwrap_or(Integrator::Taylor);
    if request.feasibility == Feasibility::Filter {
        inputs.setup.scene.require_gripper(crate::pipeline::selection::FILTER_NEEDS)?;
    }
    let vary = parse_vary(&request.vary).map_err(|e| BadInput(format!("--vary: {e}")))?;
    if vary.iter().any(|v| v.key == crate::planning::variation::VaryKey::TaskTimeLaw) {
        if let Some(t) = inputs.tasks.iter().find(|t| t.path.is_some()) {
            anyhow::bail!(BadInput(format!(
                "--vary task.time_law: {} is a path file's motion, which has no time law (vary task.duration instead)",
                t.source
            )));
        }
    }
    if !(1..=65_536).contains(&request.samples) {
        anyhow::bail!(BadInput(format!(
            "--samples: between 1 and 65536 (the Sobol design's length), got {}",
            request.samples
        )));
    }
    let joints = inputs.setup.chain.nv();
    let dims = crate::planning::variation::dimensions(&vary, joints);
    if dims > 256 {
        anyhow::bail!(BadInput(format!("--vary: {dims} design dimensions, the Sobol design has 256")));
    }
    let weights = check_weights(&request.objectives, request.weights.as_deref()).map_err(BadInput)?;
    let grip = inputs.setup.scene.gripper.grip().is_some();
    super::check_grip_objective(&request.objectives, &inputs)?;
    let work = (request.samples + 1) * inputs.tasks.len() * inputs.grasps.len();
    limits.check_input("--samples x tasks x grasps", "pipeline runs", work as f64, limits.candidates * 100)?;
    let mut extra = Vec::new();
    let claims = match &request.claims {
        Some(p) => {
            let text = read_text(p)?;
            let f: ClaimsFile = toml::from_str(&text).map_err(|e| BadInput(format!("{}: {e}", p.display())))?;
            for c in &f.claims {
                if !inputs.tasks.iter().any(|t| t.name == c.task) {
                    anyhow::bail!(BadInput(format!("{}: claim on task '{}', which is not run", p.display(), c.task)));
                }
                if !inputs.grasps.iter().any(|g| g.number == c.grasp) {
                    anyhow::bail!(BadInput(format!(
                        "{}: claim on grasp {}, which is not a candidate",
                        p.display(),
                        c.grasp
                    )));
                }
                if c.objective == Objective::Grip && !grip {
                    anyhow::bail!(BadInput(format!("{}: a grip claim needs the scene's grip model", p.display())));
                }
            }
            extra.push((p.display().to_string(), text));
            Some((f.description, f.claims))
        }
        None => None,
    };
    let digests = super::input_digests(&inputs, &selection, extra)?;
    let units = units(&vary, joints, request.samples, request.seed);
    Ok(Study { request: request.clone(), inputs, vary, units, weights, claims, digests })
}

impl Study {
    /// The units, in order.
    #[must_use]
    pub fn units(&self) -> &[Unit] {
        &self.units
    }

    /// The nominal setup.
    #[must_use]
    pub fn setup(&self) -> &crate::pipeline::Setup {
        &self.inputs.setup
    }

    /// The tasks.
    #[must_use]
    pub fn tasks(&self) -> &[crate::planning::Task] {
        &self.inputs.tasks
    }

    /// The candidates.
    #[must_use]
    pub fn grasps(&self) -> &[Grasp] {
        &self.inputs.grasps
    }
}

/// What an interrupted `robust` says.
const STOPPED: &str = "robust interrupted: nothing was written";

/// Run `robust`.
pub fn run(opts: &RobustOptions) -> anyhow::Result<()> {
    let study = prepare(&opts.request)?;
    let _lock = prepare_out_dir(&opts.out, &[if opts.shard.is_some() { "shards" } else { "report" }])?;
    let selected: Vec<usize> = match opts.shard {
        Some(s) => s.select(study.units.len()),
        None => (0..study.units.len()).collect(),
    };
    let runs = (selected.len() * study.inputs.tasks.len() * study.inputs.grasps.len()) as u64;
    let pb = progress_bar(runs, opts.quiet, "robust");
    let results = super::or_stopped(
        evaluate_units(
            &study.inputs.setup,
            &study.inputs.tasks,
            &study.inputs.grasps,
            &study.units,
            &selected,
            opts.request.feasibility,
            &|| pb.inc(1),
        ),
        STOPPED,
    )?;
    pb.finish_and_clear();
    interrupt::test_point("runs_done");
    if interrupt::requested() {
        anyhow::bail!(Interrupted(STOPPED.into()));
    }
    if let Some(s) = opts.shard {
        let path = shard::save(
            &opts.out,
            "robust",
            &opts.request,
            study.digests.clone(),
            s,
            study.units.len(),
            results.into_iter().map(|r| (r.index, r)).collect(),
        )?;
        if !opts.quiet {
            println!(
                "shard {}/{}: {} of {} units; wrote {}",
                s.k,
                s.n,
                selected.len(),
                study.units.len(),
                path.display()
            );
        }
        return Ok(());
    }
    finish(&study, &results, &opts.out, opts.quiet)
}

/// Merge a split of `robust` shards into `out`.
pub fn merge(paths: &[PathBuf], out: &Path, quiet: bool) -> anyhow::Result<()> {
    let merged = shard::read_split::<UnitResult>(paths)?;
    let request: RobustRequest = shard::decode(&merged.request)?;
    let study = prepare(&request)?;
    shard::check_inputs(&merged.inputs, &study.digests)?;
    if merged.results.len() != study.units.len() {
        anyhow::bail!(BadInput("the shards were run on another design".into()));
    }
    let _lock = prepare_out_dir(out, &["report"])?;
    finish(&study, &merged.results, out, quiet)
}

/// The reports, figures and printout from every unit's results.
fn finish(study: &Study, results: &[UnitResult], out: &Path, quiet: bool) -> anyhow::Result<()> {
    let dir = out.join("report");
    let mut all = Vec::new();
    let mut figures = Vec::new();
    for (task, report) in study.inputs.tasks.iter().zip(reports(study, results)) {
        let stem = format!("robust_{}", task.name);
        write_bytes(&dir.join(format!("{stem}.json")), json::to_pretty(&report)?.as_bytes())?;
        write_atomic(&dir.join(format!("{stem}.csv")), |w| csv::robust(w, &report))?;
        let fig = plots::p_best(
            &format!("{}: probability of being the best grasp ({} samples)", task.name, report.samples),
            &report,
        )
        .map_err(|e| anyhow::anyhow!("drawing the robust figure: {e}"))?;
        write_figure(&dir, &format!("{stem}_p_best"), &fig)?;
        let mut svgs = vec![(format!("{stem}_p_best"), fig.svg)];
        let fig = plots::metric_spread(
            &format!("{}: metrics over the samples (5-95 %, median; x: nominal)", task.name),
            &report,
        )
        .map_err(|e| anyhow::anyhow!("drawing the robust figure: {e}"))?;
        write_figure(&dir, &format!("{stem}_spread"), &fig)?;
        svgs.push((format!("{stem}_spread"), fig.svg));
        figures.push((task.name.clone(), svgs));
        all.push(report);
    }
    let claims = study
        .claims
        .as_ref()
        .map(|(d, c)| claims_report(&study.inputs.tasks, &study.inputs.grasps, &study.units, results, d, c));
    if let Some(c) = &claims {
        write_bytes(&dir.join("robust_claims.json"), json::to_pretty(c)?.as_bytes())?;
        write_atomic(&dir.join("robust_claims.csv"), |w| csv::claims(w, c))?;
    }
    let title = format!("postgrasp robust: {}", study.inputs.setup.scene.description);
    let page = crate::export::html::robust_page(&title, &all, &figures, claims.as_ref());
    write_bytes(&dir.join("index.html"), page.as_bytes())?;
    if !quiet {
        print!("{}", crate::export::markdown::robust_text(&all, claims.as_ref()));
        println!("wrote {}", dir.display());
    }
    Ok(())
}

/// The reports of a finished study, for tests and the library.
#[must_use]
pub fn reports(study: &Study, results: &[UnitResult]) -> Vec<RobustReport> {
    let labels: Vec<(usize, String)> = study.inputs.grasps.iter().map(|g| (g.number, g.label.clone())).collect();
    let grip = study.inputs.setup.scene.gripper.grip().is_some();
    study
        .inputs
        .tasks
        .iter()
        .enumerate()
        .map(|(t, task)| {
            robust_report(
                &StudyContext {
                    task: t,
                    task_name: &task.name,
                    grasps: &labels,
                    vary: &study.vary,
                    vary_text: &study.request.vary,
                    units: &study.units,
                    samples: study.request.samples,
                    seed: study.request.seed,
                    grasp_set: &study.inputs.grasp_set,
                    feasibility: study.request.feasibility,
                    objectives: &study.request.objectives,
                    weights: &study.weights,
                    grip,
                },
                results,
            )
        })
        .collect()
}
