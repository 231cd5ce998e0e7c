//! Command-line interface (clap). The only module that knows about clap; it
//! turns arguments into validated options, calls `commands::*`, and maps errors
//! to exit codes: 2 for bad input, 130 for an interruption, 1 for an internal
//! failure.

// The doc comments below are clap's help text, written for a terminal, not rustdoc.
#![allow(rustdoc::invalid_html_tags, rustdoc::broken_intra_doc_links)]

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::error::{BadInput, Failure};
use crate::metrics::objective::Norm;
use crate::planning::{GraspSelection, Limits};
use crate::study::{BaxterArm, ChainSpec, DynamicsOptions, GateSource, PayloadBox, RunSet};

/// The command line.
#[derive(Parser, Debug)]
#[command(
    name = "postgrasp",
    version,
    about = "Which grasp is best for the motion after it? Post-grasp metrics (TOV, TME, TEM), simulation and selection"
)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// A switch.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
#[allow(missing_docs)] // clap would show variant docs as help text; on and off say it all
pub enum OnOff {
    On,
    Off,
}

/// One of Baxter's arms.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Arm {
    /// base -> left_gripper
    Left,
    /// base -> right_gripper
    Right,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Inverse dynamics, mass matrix, Jacobian and metrics for each row of a CSV of joint states.
    Dynamics(DynamicsArgs),
    /// The paper pipeline: IK and the three post-grasp metrics for every task x grasp, compared per task.
    Evaluate(EvaluateArgs),
    /// Scan object positions on the table: is every task x grasp run reachable with a joint-limit margin?
    Reach(ReachArgs),
    /// Compare the grasps of one task as a multi-objective problem: Pareto ranks, weighted sums, knee.
    Pareto(ParetoArgs),
    /// Simulate one task x grasp in rapier with computed-torque control and compare with the analytic core.
    Simulate(SimulateArgs),
    /// The main job: the paper's 3 tasks x 10 grasps on the embedded scene: the analytic
    /// evaluation (as `evaluate`) plus a simulation of every run, compared.
    Sweep(SweepArgs),
    /// Grasp choice under an uncertain scene: every grasp on sampled scene variants, per task
    /// the probability of being best, spreads, rank agreement, robust choices, sensitivity.
    Robust(RobustArgs),
    /// Combine the shard files of `--shard K/N` runs into the single-machine outputs.
    Merge(MergeArgs),
}

/// `--grasps SOURCE[:IDS]`.
fn parse_selection(s: &str) -> Result<GraspSelection, String> {
    s.parse()
}

/// `postgrasp robust`.
#[derive(Args, Debug)]
pub struct RobustArgs {
    #[command(flatten)]
    files: RunFiles,
    /// Samples of the scrambled Sobol design (1..65536).
    #[arg(long, default_value_t = 64)]
    samples: usize,
    /// The design's seed.
    #[arg(long, default_value_t = 1)]
    seed: u32,
    /// What varies: KEY=SPREAD or KEY={a|b|...}, comma-separated; keys object.position (m),
    /// object.yaw_deg (deg), object.mass (relative), task.duration (relative), task.time_law,
    /// start (rad), gravity, ik.null_space_gain (relative).
    #[arg(long)]
    vary: String,
    /// The objectives compared, two or more of tov, tme, tem, grip.
    #[arg(long, value_parser = objective_list, default_value = "tov,tme,tem")]
    objectives: List<crate::metrics::objective::Objective>,
    /// Weights of the objectives' costs, one per objective (default: all 1).
    #[arg(long, value_parser = numbers)]
    weights: Option<List<f64>>,
    /// What makes a grasp infeasible: filter (as pareto: gripper, collisions, velocity and torque
    /// limits, IK, joint limits) or pipeline (as evaluate: IK and joint limits only).
    #[arg(long, value_enum, default_value = "filter")]
    feasibility: FeasibilityArg,
    /// Override the IK integrator (default taylor, for screening; rk4 is the reference).
    #[arg(long, value_parser = parse_integrator)]
    integrator: Option<crate::kinematics::ik::Integrator>,
    /// A claims file (TOML [[claims]] task, objective, grasp): how often each holds.
    #[arg(long)]
    claims: Option<PathBuf>,
    /// Output directory (report/robust_<task>.*; with --shard, shards/).
    #[arg(long, default_value = "recordings")]
    out: PathBuf,
    /// Run only the K-th of N slices of the work (K from 1) and write a shard file for `merge`.
    #[arg(long)]
    shard: Option<crate::study::Shard>,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    large: Large,
}

/// Which checks make a grasp infeasible in `robust`.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum FeasibilityArg {
    /// The feasibility filter of pareto
    Filter,
    /// The pipeline's own failures only, as evaluate
    Pipeline,
}

/// `postgrasp merge`.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Shard files, or directories holding them (DIR/shards/*.bin or DIR/*.bin).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Output directory of the merged result.
    #[arg(long, default_value = "recordings")]
    out: PathBuf,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
}

/// `postgrasp dynamics`.
#[derive(Args, Debug)]
pub struct DynamicsArgs {
    /// Robot description (default: urdf/baxter.urdf).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// The chain's base link (default: the URDF's root link).
    #[arg(long)]
    base: Option<String>,
    /// The chain's tip frame (a link of the URDF).
    #[arg(long)]
    tip: Option<String>,
    /// Baxter's shorthand for --base base --tip <arm>_gripper (the default on Baxter's URDF).
    #[arg(long, value_enum, conflicts_with = "tip")]
    arm: Option<Arm>,
    /// Frame for the pose, Jacobian, metrics and payload offset (default: the tip; with a tool offset, `tcp`).
    #[arg(long)]
    frame: Option<String>,
    /// A tool frame `tcp` fixed beyond the tip at X,Y,Z (m) and optionally turned by
    /// ROLL,PITCH,YAW (rad; R = Rz·Ry·Rx), as a scene's `[robot] tool_offset`.
    #[arg(long, value_parser = offset, allow_hyphen_values = true)]
    tool_offset: Option<[f64; 6]>,
    /// Gravity (0, 0, -9.81) m/s² in the base frame, or none.
    #[arg(long, value_enum, default_value = "on")]
    gravity: OnOff,
    /// Add the URDF joint damping d·v to the torques.
    #[arg(long, value_enum, default_value = "off")]
    damping: OnOff,
    /// Payload mass (kg): a uniform box fixed to --frame.
    #[arg(long)]
    payload_mass: Option<f64>,
    /// Payload box edge lengths LX,LY,LZ (m).
    #[arg(long, value_parser = triple)]
    payload_box: Option<[f64; 3]>,
    /// Payload centre in --frame, X,Y,Z (m).
    #[arg(long, value_parser = triple, allow_hyphen_values = true)]
    payload_xyz: Option<[f64; 3]>,
    /// Payload orientation in --frame, roll,pitch,yaw (rad; R = Rz·Ry·Rx).
    #[arg(long, value_parser = triple, allow_hyphen_values = true)]
    payload_rpy: Option<[f64; 3]>,
    /// Input CSV: header with q_<joint>, v_<joint>, a_<joint> (and optionally ux,uy,uz,wx,wy,wz).
    #[arg(long)]
    input: PathBuf,
    /// Output CSV.
    #[arg(long)]
    output: PathBuf,
    #[command(flatten)]
    large: Large,
}

/// The scene, tasks and grasps to run.
#[derive(Args, Debug, Clone)]
pub struct RunFiles {
    /// Scene file (default: the embedded scenes/paper.toml).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Task file; repeat for several (default: the embedded paper tasks 1-3).
    #[arg(long = "task")]
    tasks: Vec<PathBuf>,
    /// Grasps: SOURCE[:IDS], SOURCE paper (the scene's [grasps]), dense (its [grasp_space]) or a
    /// candidate file (.csv/.json), IDS labels or 1-based positions (paper:1,4  planner.csv:g7);
    /// plain numbers like 1,6,10 mean paper:1,6,10.
    #[arg(long, default_value = "paper", value_parser = parse_selection)]
    grasps: GraspSelection,
}

impl RunFiles {
    fn runs(self, gravity: Option<bool>, grasp_model: Option<crate::planning::GraspModel>, large: Large) -> RunSet {
        RunSet {
            scene: self.scene,
            tasks: self.tasks,
            grasps: self.grasps.to_string(),
            gravity,
            grasp_model,
            allow_large: large.allow_large,
        }
    }
}

/// Which scene, tasks and grasps to run, with gravity.
#[derive(Args, Debug, Clone)]
pub struct RunSelection {
    #[command(flatten)]
    files: RunFiles,
    /// Override the scene's gravity setting.
    #[arg(long, value_enum)]
    gravity: Option<OnOff>,
    #[command(flatten)]
    large: Large,
}

/// `--check`, `--checks FILE`.
#[derive(Args, Debug, Clone)]
pub struct CheckArgs {
    /// Evaluate the scene's [checks] gates after the runs; exit 1 when one fails; writes report/checks.json and report/junit.xml.
    #[arg(long)]
    check: bool,
    /// Take the gates from this TOML file's [checks] table instead of the scene's; implies --check.
    #[arg(long, value_name = "FILE")]
    checks: Option<PathBuf>,
}

impl CheckArgs {
    fn source(self) -> Option<GateSource> {
        match (self.check, self.checks) {
            (_, Some(p)) => Some(GateSource::File(p)),
            (true, None) => Some(GateSource::Scene),
            (false, None) => None,
        }
    }
}

/// `--allow-large`.
#[derive(Args, Debug, Clone, Copy)]
pub struct Large {
    /// Lift the limits on sizes the inputs imply (waypoints, steps, grid points, candidates; see docs/commands.md).
    #[arg(long)]
    allow_large: bool,
}

impl Large {
    fn limits(self) -> Limits {
        Limits { allow_large: self.allow_large, ..Limits::default() }
    }
}

/// `postgrasp evaluate`.
#[derive(Args, Debug)]
pub struct EvaluateArgs {
    #[command(flatten)]
    runs: RunSelection,
    /// Output directory (waypoints/, report/).
    #[arg(long, default_value = "recordings")]
    out: PathBuf,
    /// Compare grasps by the integral of each metric or by its L2 norm.
    #[arg(long, value_enum, default_value = "integral")]
    norm: NormArg,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    #[command(flatten)]
    gates: CheckArgs,
}

/// `postgrasp reach`.
#[derive(Args, Debug)]
pub struct ReachArgs {
    /// Scene file (default: the embedded scenes/paper.toml).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Task file; repeat for several (default: the embedded paper tasks 1-3).
    #[arg(long = "task")]
    tasks: Vec<PathBuf>,
    /// Half-width of the scan around the scene's object position (m).
    #[arg(long, default_value_t = 0.06)]
    span: f64,
    /// Grid spacing (m).
    #[arg(long, default_value_t = 0.02)]
    step: f64,
    /// Required margin to every joint limit (rad).
    #[arg(long, default_value_t = 0.05)]
    margin: f64,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    large: Large,
}

/// `postgrasp pareto`.
#[derive(Args, Debug)]
pub struct ParetoArgs {
    /// Scene file (default: the embedded scenes/paper.toml).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Task file.
    #[arg(long)]
    task: PathBuf,
    /// Grasps: SOURCE[:IDS], SOURCE paper (the scene's [grasps]), dense (its [grasp_space]) or a
    /// candidate file (.csv/.json), IDS labels or 1-based positions (paper:1,4  planner.csv:g7);
    /// plain numbers like 1,6,10 mean paper:1,6,10.
    #[arg(long, default_value = "paper", value_parser = parse_selection)]
    grasps: GraspSelection,
    /// Override the scene's gravity setting.
    #[arg(long)]
    gravity: Option<OnOff>,
    /// Override the scene's [ik] integrator: rk4 (reference) or taylor (screening).
    #[arg(long, value_parser = parse_integrator)]
    integrator: Option<crate::kinematics::ik::Integrator>,
    /// The objectives compared, two or more of tov, tme, tem, grip (grip needs [gripper] force and friction).
    #[arg(long, value_parser = objective_list, default_value = "tov,tme,tem")]
    objectives: List<crate::metrics::objective::Objective>,
    /// Weights of the objectives' costs for the weighted-sum choice, one per objective (default: all 1).
    #[arg(long, value_parser = numbers)]
    weights: Option<List<f64>>,
    /// Output directory (report/pareto_<task>.*).
    #[arg(long, default_value = "recordings")]
    out: PathBuf,
    /// Evaluate only the K-th of N slices of the candidates (K from 1) and write a shard file for `merge`.
    #[arg(long)]
    shard: Option<crate::study::Shard>,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    large: Large,
}

/// What `simulate` and `sweep` share: how the hand holds the object and what
/// each simulated run writes.
#[derive(Args, Debug)]
struct SimFlags {
    /// Do not write MCAP recordings.
    #[arg(long)]
    no_record: bool,
    /// Also write each run's per-step simulation log sim/<task>_gNN.csv or sim/<task>_<label>.csv (about 13 MB per run).
    #[arg(long)]
    step_logs: bool,
    /// A folder where recordings look for the URDF's visual meshes (package://NAME/... as DIR/NAME/...); repeat for several; before the scene's [robot] mesh_path and the URDF's own folders.
    #[arg(long, value_name = "DIR")]
    mesh_path: Vec<PathBuf>,
    /// How the hand holds the object: fixed (welded where it is at the grasp) or friction (two fingers squeeze it; needs [gripper] force and friction). Default: the scene's [gripper] model.
    #[arg(long)]
    grasp_model: Option<crate::planning::GraspModel>,
}

impl SimFlags {
    fn outputs(self) -> crate::study::SimOutputs {
        crate::study::SimOutputs { record: !self.no_record, step_logs: self.step_logs, mesh_path: self.mesh_path }
    }
}

/// `postgrasp simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Scene file (default: the embedded scenes/paper.toml).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Task file.
    #[arg(long)]
    task: PathBuf,
    /// The scene's grasp number: short for --grasps paper:N.
    #[arg(long, conflicts_with = "grasps", required_unless_present = "grasps")]
    grasp: Option<usize>,
    /// The one grasp to simulate: SOURCE:ID as for evaluate (paper:4, dense:<label>, planner.csv:g7).
    #[arg(long, value_parser = parse_selection)]
    grasps: Option<GraspSelection>,
    /// Output directory (sim/, <task>_gNN.mcap or <task>_<label>.mcap).
    #[arg(long, default_value = "recordings")]
    out: PathBuf,
    #[command(flatten)]
    sim: SimFlags,
    #[command(flatten)]
    large: Large,
}

/// `postgrasp sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    runs: RunSelection,
    /// Output directory (waypoints/, sim/, report/, <task>_gNN.mcap).
    #[arg(long, default_value = "recordings")]
    out: PathBuf,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    sim: SimFlags,
    /// Run only the K-th of N slices of the (task, grasp) runs (K from 1) and write a shard file for `merge`.
    #[arg(long)]
    shard: Option<crate::study::Shard>,
    #[command(flatten)]
    gates: CheckArgs,
}

/// The metric scalar the comparison uses.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum NormArg {
    /// ∫ f ds, as in the paper's equations
    Integral,
    /// sqrt(∫ f² ds), as in the paper's figure caption
    L2,
}

/// What `evaluate` prints.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    /// Tables
    Text,
    /// The summary as JSON
    Json,
}

/// A comma-separated list given as one argument (clap would read a `Vec` as repeated arguments).
#[derive(Clone, Debug, PartialEq)]
pub struct List<T>(pub Vec<T>);

/// Parse a comma-separated list of finite numbers.
fn numbers(s: &str) -> Result<List<f64>, String> {
    s.split(',')
        .map(str::trim)
        .map(|p| p.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("'{p}' is not a finite number")))
        .collect::<Result<_, _>>()
        .map(List)
}

fn objective_list(s: &str) -> Result<List<crate::metrics::objective::Objective>, String> {
    crate::metrics::objective::Objective::parse_list(s).map(List)
}

/// Parse `X,Y,Z` into three finite numbers.
fn triple(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("expected three comma-separated numbers X,Y,Z, got '{s}'"));
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = p.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("'{p}' is not a finite number"))?;
    }
    Ok(out)
}

/// `X,Y,Z` or `X,Y,Z,ROLL,PITCH,YAW`.
fn offset(s: &str) -> Result<[f64; 6], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 && parts.len() != 6 {
        return Err(format!("expected X,Y,Z or X,Y,Z,ROLL,PITCH,YAW (m, rad), got '{s}'"));
    }
    let mut out = [0.0; 6];
    out[..3].copy_from_slice(&triple(&parts[..3].join(","))?);
    if parts.len() == 6 {
        out[3..].copy_from_slice(&triple(&parts[3..].join(","))?);
    }
    Ok(out)
}

fn parse_integrator(s: &str) -> Result<crate::kinematics::ik::Integrator, String> {
    match s {
        "rk4" => Ok(crate::kinematics::ik::Integrator::Rk4),
        "taylor" => Ok(crate::kinematics::ik::Integrator::Taylor),
        _ => Err(format!("'{s}' is not an integrator: rk4 or taylor")),
    }
}

fn on(x: OnOff) -> bool {
    x == OnOff::On
}

impl DynamicsArgs {
    fn options(self) -> Result<DynamicsOptions, BadInput> {
        let any_payload_geometry =
            self.payload_box.is_some() || self.payload_xyz.is_some() || self.payload_rpy.is_some();
        let payload = match (self.payload_mass, self.payload_box) {
            (Some(mass), Some(size)) => {
                if !mass.is_finite() || mass <= 0.0 {
                    return Err(BadInput(format!("--payload-mass must be positive and finite, got {mass:?}")));
                }
                if size.iter().any(|x| !x.is_finite() || *x <= 0.0) {
                    return Err(BadInput(format!("--payload-box sizes must be positive and finite, got {size:?}")));
                }
                let (xyz, rpy) = (self.payload_xyz.unwrap_or([0.0; 3]), self.payload_rpy.unwrap_or([0.0; 3]));
                Some(PayloadBox { mass, size, xyz, rpy })
            }
            (Some(_), None) => return Err(BadInput("--payload-mass needs --payload-box LX,LY,LZ".into())),
            (None, Some(_)) => return Err(BadInput("--payload-box needs --payload-mass".into())),
            (None, None) if any_payload_geometry => {
                return Err(BadInput("--payload-xyz/--payload-rpy need --payload-mass and --payload-box".into()))
            }
            (None, None) => None,
        };
        if self.input == self.output {
            return Err(BadInput(format!("--input and --output are the same file {}", self.input.display())));
        }
        if self.arm.is_some() && self.base.is_some() {
            return Err(BadInput("--arm sets the base to Baxter's `base`: give --base with --tip instead".into()));
        }
        let chain = match (self.arm, self.tip) {
            (Some(arm), None) => ChainSpec::Baxter(if arm == Arm::Left { BaxterArm::Left } else { BaxterArm::Right }),
            (None, Some(tip)) => ChainSpec::BaseTip { base: self.base, tip },
            (None, None) if self.urdf.is_none() => ChainSpec::Baxter(BaxterArm::Left),
            (None, None) => return Err(BadInput(
                "--tip FRAME is needed: name the chain's tip link of this URDF (and --base LINK if it is not the root)"
                    .into(),
            )),
            (Some(_), Some(_)) => return Err(BadInput("--arm and --tip contradict each other: give one".into())),
        };
        Ok(DynamicsOptions {
            urdf: self.urdf.unwrap_or_else(|| PathBuf::from("urdf/baxter.urdf")),
            chain,
            frame: self.frame,
            tool_offset: self.tool_offset,
            gravity: on(self.gravity),
            damping: on(self.damping),
            payload,
            input: self.input,
            output: self.output,
            limits: self.large.limits(),
        })
    }
}

impl RunSelection {
    fn runs(self, grasp_model: Option<crate::planning::GraspModel>) -> RunSet {
        self.files.runs(self.gravity.map(on), grasp_model, self.large)
    }
}

fn execute(cli: Cli) -> Result<(), Failure> {
    use crate::commands;
    use crate::study::{EvaluateRequest, ParetoRequest, RobustRequest, SimulateRequest, SweepRequest};
    match cli.command {
        Command::Dynamics(a) => commands::dynamics(&a.options()?),
        Command::Evaluate(a) => {
            let norm = match a.norm {
                NormArg::Integral => Norm::Integral,
                NormArg::L2 => Norm::L2,
            };
            let request = EvaluateRequest { runs: a.runs.runs(None), norm, json: a.format == Format::Json };
            commands::evaluate(&request, &a.out, a.quiet, a.gates.source().as_ref())
        }
        Command::Reach(a) => commands::reach(&crate::study::ReachOptions {
            scene: a.scene,
            tasks: a.tasks,
            span: a.span,
            step: a.step,
            margin: a.margin,
            quiet: a.quiet,
            limits: a.large.limits(),
        }),
        Command::Pareto(a) => {
            let runs = RunSet {
                scene: a.scene,
                tasks: vec![a.task],
                grasps: a.grasps.to_string(),
                gravity: a.gravity.map(on),
                grasp_model: None,
                allow_large: a.large.allow_large,
            };
            let request = ParetoRequest {
                runs,
                objectives: a.objectives.0,
                weights: a.weights.map(|w| w.0),
                integrator: a.integrator,
            };
            commands::pareto(&request, &a.out, a.quiet, a.shard)
        }
        Command::Simulate(a) => {
            let grasps = match (a.grasp, a.grasps) {
                (Some(n), _) => GraspSelection::scene_numbers(&[n]),
                (None, Some(g)) => g,
                (None, None) => GraspSelection::scene(),
            };
            let runs = RunSet {
                scene: a.scene,
                tasks: vec![a.task],
                grasps: grasps.to_string(),
                gravity: None,
                grasp_model: a.sim.grasp_model,
                allow_large: a.large.allow_large,
            };
            commands::simulate(&SimulateRequest { runs, outputs: a.sim.outputs() }, &a.out)
        }
        Command::Robust(a) => {
            let runs = a.files.runs(None, None, a.large);
            let request = RobustRequest {
                runs,
                samples: a.samples,
                seed: a.seed,
                vary: a.vary,
                objectives: a.objectives.0,
                weights: a.weights.map(|w| w.0),
                feasibility: match a.feasibility {
                    FeasibilityArg::Filter => crate::pipeline::robust::Feasibility::Filter,
                    FeasibilityArg::Pipeline => crate::pipeline::robust::Feasibility::Pipeline,
                },
                integrator: a.integrator,
                claims: a.claims,
            };
            commands::robust(&request, &a.out, a.quiet, a.shard)
        }
        Command::Merge(a) => commands::merge(&a.shards, &a.out, a.quiet),
        Command::Sweep(a) => {
            let request = SweepRequest { runs: a.runs.runs(a.sim.grasp_model), outputs: a.sim.outputs() };
            commands::sweep(&request, &a.out, a.quiet, a.shard, a.gates.source().as_ref())
        }
    }
}

/// Set by the panic hook when a `print!` met a closed stdout.
static STDOUT_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether an error is a write to a closed pipe.
fn broken_pipe(e: &Failure) -> bool {
    matches!(e, Failure::Write(w) if w.error.kind() == std::io::ErrorKind::BrokenPipe)
}

/// Run the CLI; returns the process exit code. Panics are caught and reported
/// as internal errors (exit 1) without Rust's panic banner.
pub fn main() -> i32 {
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        // A closed stdout (`postgrasp ... | head`): print! panics on EPIPE; stop quietly.
        if msg.contains("failed printing to stdout") && msg.contains("Broken pipe") {
            STDOUT_CLOSED.store(true, std::sync::atomic::Ordering::SeqCst);
            return;
        }
        let loc = info.location().map(|l| format!(" ({}:{})", l.file(), l.line())).unwrap_or_default();
        eprintln!("postgrasp: internal error, please report it: {msg}{loc}");
    }));
    // Ctrl-C and SIGTERM: long commands stop at a point where nothing is half-written.
    let _ = ctrlc::set_handler(crate::pipeline::interrupt::request);
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match std::panic::catch_unwind(|| execute(cli)) {
        Ok(Ok(())) => 0,
        // Nobody reads what is left to print: exit quietly, as ripgrep does.
        Ok(Err(e)) if broken_pipe(&e) => 0,
        Err(_) if STDOUT_CLOSED.load(std::sync::atomic::Ordering::SeqCst) => 0,
        Ok(Err(e)) => {
            eprintln!("postgrasp: error: {e}");
            let mut cause = std::error::Error::source(&e);
            while let Some(c) = cause {
                eprintln!("  caused by: {c}");
                cause = c.source();
            }
            e.exit_code()
        }
        Err(_) => 1,
    }
}
