//! One thin function per subcommand: the options clap parsed (`cli.rs`) in,
//! one study ([`crate::study`]) prepared and run, nothing else.

use std::path::{Path, PathBuf};

use crate::error::StudyResult;
use crate::study::{self, Console, GateSource, Shard, Study};

/// `postgrasp evaluate`: the analytic pipeline of every (task, grasp).
pub fn evaluate(
    request: &study::EvaluateRequest,
    out: &Path,
    quiet: bool,
    check: Option<&GateSource>,
) -> StudyResult<()> {
    let evaluation = study::Evaluation::prepare(request)?.checked(check)?;
    // The JSON summary goes to stdout alone: no tables, no progress bar.
    study::run(&evaluation, out, None, &Console::new(quiet || request.json))?;
    Ok(())
}

/// `postgrasp sweep`, the main job: every (task, grasp) evaluated, then simulated and compared.
pub fn sweep(
    request: &study::SweepRequest,
    out: &Path,
    quiet: bool,
    shard: Option<Shard>,
    check: Option<&GateSource>,
) -> StudyResult<()> {
    let sweep = study::Sweep::prepare(request)?.checked(check, shard)?;
    study::run(&sweep, out, shard, &Console::new(quiet))?;
    Ok(())
}

/// `postgrasp simulate`: one (task, grasp) in the rapier world; what it printed is the table.
pub fn simulate(request: &study::SimulateRequest, out: &Path) -> StudyResult<()> {
    study::run(&study::Simulation::prepare(request)?, out, None, &Console::new(false))?;
    Ok(())
}

/// `postgrasp pareto`: the candidates of one task as a multi-objective problem.
pub fn pareto(request: &study::ParetoRequest, out: &Path, quiet: bool, shard: Option<Shard>) -> StudyResult<()> {
    study::run(&study::Comparison::prepare(request)?, out, shard, &Console::new(quiet))?;
    Ok(())
}

/// `postgrasp robust`: grasp choice under an uncertain scene, and the claims that survive it.
pub fn robust(request: &study::RobustRequest, out: &Path, quiet: bool, shard: Option<Shard>) -> StudyResult<()> {
    study::run(&study::Robustness::prepare(request)?, out, shard, &Console::new(quiet))?;
    Ok(())
}

/// `postgrasp merge`: the shard files of one split into one machine's outputs.
pub fn merge(shards: &[PathBuf], out: &Path, quiet: bool) -> StudyResult<()> {
    study::merge(shards, out, &Console::new(quiet))
}

/// `postgrasp reach`: the object positions from which every run is reachable, printed.
pub fn reach(options: &study::ReachOptions) -> StudyResult<()> {
    print!("{}", study::reach_table(options)?);
    Ok(())
}

/// `postgrasp dynamics`: a table of joint states through the dynamics.
pub fn dynamics(options: &study::DynamicsOptions) -> StudyResult<()> {
    let rows = study::write_dynamics(options)?;
    eprintln!("postgrasp dynamics: {rows} rows -> {}", options.output.display());
    Ok(())
}
