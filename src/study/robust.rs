//! `postgrasp robust`: grasp choice under an uncertain scene
//! ([`crate::pipeline::robust`]): every grasp of every task on the nominal
//! scene, one-at-a-time variants and a scrambled Sobol design over `--vary`;
//! per task `report/robust_<task>.json|csv` and two figures; with `--claims`,
//! how often each claim holds (`report/robust_claims.json|csv`). With
//! `--shard K/N` only the K-th slice of the units, written as a shard file for
//! `postgrasp merge`.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{check_grip_objective, drawn, pretty, write_figure, Console, Prepared, RunSet, Shard, Study};
use crate::error::{BadInput, StudyResult};
use crate::export::{csv, plots};
use crate::kinematics::ik::Integrator;
use crate::metrics::objective::{check_weights, Objective};
use crate::output::{write_atomic, write_bytes};
use crate::pipeline::claims::{claims_report, Claim, ClaimsFile};
use crate::pipeline::robust::{
    evaluate_units, robust_report, units, Feasibility, RobustReport, StudyContext, Unit, UnitResult,
};
use crate::pipeline::Inputs;
use crate::planning::variation::{parse_vary, Vary};
use crate::planning::Grasp;

/// Everything that decides `robust`'s outputs (what every shard of a split shares).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobustRequest {
    /// The scene, tasks and grasps (no gravity or grasp model override).
    pub runs: RunSet,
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
    pub claims: Option<std::path::PathBuf>,
}

/// `robust` ready to run: inputs, candidates, units, and the digests of every input file.
pub struct Robustness {
    base: Prepared<RobustRequest>,
    vary: Vec<Vary>,
    units: Vec<Unit>,
    weights: Vec<f64>,
    claims: Option<(String, Vec<Claim>)>,
}

fn read_text(p: &Path) -> Result<String, BadInput> {
    crate::input::read_text_bounded(p, crate::input::MAX_TEXT_FILE_BYTES, false)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", p.display())))
}

/// The claims of `path`, checked against the study's tasks and grasps, and its text (for its digest).
fn read_claims(path: &Path, inputs: &Inputs) -> StudyResult<((String, Vec<Claim>), String)> {
    let text = read_text(path)?;
    let f: ClaimsFile = toml::from_str(&text).map_err(|e| BadInput(format!("{}: {e}", path.display())))?;
    let grip = inputs.setup.scene.gripper.grip().is_some();
    for c in &f.claims {
        if !inputs.tasks.iter().any(|t| t.name == c.task) {
            return Err(BadInput(format!("{}: claim on task '{}', which is not run", path.display(), c.task)).into());
        }
        if !inputs.grasps.iter().any(|g| g.number == c.grasp) {
            return Err(
                BadInput(format!("{}: claim on grasp {}, which is not a candidate", path.display(), c.grasp)).into()
            );
        }
        if c.objective == Objective::Grip && !grip {
            return Err(BadInput(format!("{}: a grip claim needs the scene's grip model", path.display())).into());
        }
    }
    Ok(((f.description, f.claims), text))
}

/// What an interrupted `robust` says.
const STOPPED: &str = "robust interrupted: nothing was written";

impl Study for Robustness {
    const NAME: &'static str = "robust";
    const WRITES_PER_UNIT: bool = false;
    const UNITS: &'static str = "units";
    type Request = RobustRequest;
    type Result = UnitResult;
    type Output = Vec<RobustReport>;

    /// Load and check everything a request names.
    fn prepare(request: &RobustRequest) -> StudyResult<Robustness> {
        let runs = &request.runs;
        let mut inputs = runs.inputs()?;
        let limits = runs.limits();
        inputs.setup.scene.ik.integrator = request.integrator.unwrap_or(Integrator::Taylor);
        if request.feasibility == Feasibility::Filter {
            inputs.setup.scene.require_gripper(crate::pipeline::comparison::FILTER_NEEDS)?;
        }
        let vary = parse_vary(&request.vary).map_err(|e| BadInput(format!("--vary: {e}")))?;
        if vary.iter().any(|v| v.key == crate::planning::variation::VaryKey::TaskTimeLaw) {
            if let Some(t) = inputs.tasks.iter().find(|t| t.path.is_some()) {
                return Err(BadInput(format!(
                    "--vary task.time_law: {} is a path file's motion, which has no time law (vary task.duration instead)",
                    t.source
                ))
                .into());
            }
        }
        if !(1..=65_536).contains(&request.samples) {
            return Err(BadInput(format!(
                "--samples: between 1 and 65536 (the Sobol design's length), got {}",
                request.samples
            ))
            .into());
        }
        let joints = inputs.setup.chain.nv();
        let dims = crate::planning::variation::dimensions(&vary, joints);
        if dims > 256 {
            return Err(BadInput(format!("--vary: {dims} design dimensions, the Sobol design has 256")).into());
        }
        let weights = check_weights(&request.objectives, request.weights.as_deref()).map_err(BadInput)?;
        check_grip_objective(&request.objectives, &inputs)?;
        let work = (request.samples + 1) * inputs.tasks.len() * inputs.grasps.len();
        limits.check_input("--samples x tasks x grasps", "pipeline runs", work as f64, limits.candidates * 100)?;
        let (claims, extra) = match &request.claims {
            Some(p) => {
                let (claims, text) = read_claims(p, &inputs)?;
                (Some(claims), vec![(p.display().to_string(), text)])
            }
            None => (None, Vec::new()),
        };
        let digests = super::input_digests(&inputs, &runs.selection()?, extra)?;
        let units = units(&vary, joints, request.samples, request.seed);
        let base = Prepared { request: request.clone(), inputs, digests };
        Ok(Robustness { base, vary, units, weights, claims })
    }
    fn prepared(&self) -> &Prepared<RobustRequest> {
        &self.base
    }
    fn unit_count(&self) -> usize {
        self.units.len()
    }
    fn folders(&self) -> Vec<&'static str> {
        vec!["report"]
    }
    fn progress(&self, selected: usize) -> (u64, &'static str) {
        ((selected * self.base.inputs.tasks.len() * self.base.inputs.grasps.len()) as u64, "robust")
    }
    fn stopped(&self, _: Option<Shard>) -> String {
        STOPPED.into()
    }
    fn evaluate(&self, selected: &[usize], _: &Path, progress: &(dyn Fn() + Sync)) -> StudyResult<Vec<UnitResult>> {
        let i = &self.base.inputs;
        Ok(evaluate_units(
            &i.setup,
            &i.tasks,
            &i.grasps,
            &self.units,
            selected,
            self.base.request.feasibility,
            progress,
        )?)
    }
    /// The reports, figures and printout from every unit's results.
    fn finish(&self, results: Vec<UnitResult>, out: &Path, console: &Console) -> StudyResult<Vec<RobustReport>> {
        let dir = out.join("report");
        let mut all = Vec::new();
        let mut figures = Vec::new();
        for (task, report) in self.base.inputs.tasks.iter().zip(self.reports(&results)) {
            let stem = format!("robust_{}", task.name);
            write_bytes(&dir.join(format!("{stem}.json")), pretty(&report)?.as_bytes())?;
            write_atomic(&dir.join(format!("{stem}.csv")), |w| csv::robust(w, &report))?;
            let title = format!("{}: probability of being the best grasp ({} samples)", task.name, report.samples);
            let fig = drawn("the robust figure", plots::p_best(&title, &report))?;
            write_figure(&dir, &format!("{stem}_p_best"), &fig)?;
            let mut svgs = vec![(format!("{stem}_p_best"), fig.svg)];
            let title = format!("{}: metrics over the samples (5-95 %, median; x: nominal)", task.name);
            let fig = drawn("the robust figure", plots::metric_spread(&title, &report))?;
            write_figure(&dir, &format!("{stem}_spread"), &fig)?;
            svgs.push((format!("{stem}_spread"), fig.svg));
            figures.push((task.name.clone(), svgs));
            all.push(report);
        }
        let i = &self.base.inputs;
        let claims = self.claims.as_ref().map(|(d, c)| claims_report(&i.tasks, &i.grasps, &self.units, &results, d, c));
        if let Some(c) = &claims {
            write_bytes(&dir.join("robust_claims.json"), pretty(c)?.as_bytes())?;
            write_atomic(&dir.join("robust_claims.csv"), |w| csv::claims(w, c))?;
        }
        let title = format!("postgrasp robust: {}", i.setup.scene.description);
        let page = crate::export::html::robust_page(&title, &all, &figures, claims.as_ref());
        write_bytes(&dir.join("index.html"), page.as_bytes())?;
        let text = crate::export::markdown::robust_text(&all, claims.as_ref());
        console.say(&format!("{text}wrote {}\n", dir.display()));
        Ok(all)
    }
}

impl Robustness {
    /// The units, in order.
    #[must_use]
    pub fn units(&self) -> &[Unit] {
        &self.units
    }

    /// The candidates.
    #[must_use]
    pub fn grasps(&self) -> &[Grasp] {
        &self.base.inputs.grasps
    }

    /// The reports of a finished study, one per task.
    #[must_use]
    pub fn reports(&self, results: &[UnitResult]) -> Vec<RobustReport> {
        let (study, inputs, request) = (self, &self.base.inputs, &self.base.request);
        let labels: Vec<(usize, String)> = inputs.grasps.iter().map(|g| (g.number, g.label.clone())).collect();
        let grip = inputs.setup.scene.gripper.grip().is_some();
        inputs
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
                        vary_text: &request.vary,
                        units: &study.units,
                        samples: request.samples,
                        seed: request.seed,
                        grasp_set: &inputs.grasp_set,
                        feasibility: request.feasibility,
                        objectives: &request.objectives,
                        weights: &study.weights,
                        grip,
                    },
                    results,
                )
            })
            .collect()
    }
}
