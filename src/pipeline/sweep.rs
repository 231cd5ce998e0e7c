//! The task x grasp sweep of the analytic pipeline: every run in parallel
//! (rayon), collected in input order, then compared per task.

use rayon::prelude::*;

use crate::metrics::objective::{select, Norm, Selection, Values};
use crate::pipeline::feasibility::{run_mark, Rejection, TableClearance};
use crate::pipeline::run::{evaluate_run, RunResult};
use crate::pipeline::setup::Inputs;
use crate::pipeline::status::RunStatus;
use crate::planning::Task;

/// Runs of one task and the comparison across its grasps.
pub struct TaskOutcome<'a> {
    /// The task.
    pub task: &'a Task,
    /// One run per grasp, in the inputs' grasp order.
    pub runs: Vec<RunResult>,
    /// Per run, what the tables mark beside its status
    /// ([`crate::pipeline::feasibility::run_mark`]).
    pub marks: Vec<Option<Rejection>>,
    /// Best grasps, normalised values and the verdict.
    pub selection: Selection,
}

/// Whether a run of `outcomes` was stopped by Ctrl-C or SIGTERM. This, not the
/// signal itself, is what the summaries, the report and the exit code say: a
/// signal that arrives after the last run has finished changes nothing (the
/// outputs are complete, the exit code is 0).
#[must_use]
pub fn any_interrupted(outcomes: &[TaskOutcome]) -> bool {
    outcomes.iter().flat_map(|o| &o.runs).any(|r| r.status == RunStatus::Interrupted)
}

/// The objective values of a run that succeeded, by `norm`.
#[must_use]
pub fn objectives(r: &RunResult, norm: Norm) -> Option<Values> {
    if r.status != RunStatus::Ok {
        return None;
    }
    r.metrics.as_ref().map(|m| m.values(norm))
}

/// Evaluate every (task, grasp) in parallel, keeping every waypoint; results in
/// input order, whatever the thread count. `finished` is called with each run as
/// soon as it ends (to write its files while the others go on, and to count progress).
pub fn evaluate_all<'a>(
    inputs: &'a Inputs,
    norm: Norm,
    finished: &(dyn Fn(&Task, &RunResult) -> crate::error::StudyResult<()> + Sync),
) -> crate::error::StudyResult<Vec<TaskOutcome<'a>>> {
    let all: Vec<usize> = (0..inputs.pairs().len()).collect();
    Ok(outcomes(inputs, evaluate_pairs(inputs, &all, finished)?, norm))
}

/// Evaluate the (task, grasp) pairs `selected` (indices into [`Inputs::pairs`])
/// in parallel, keeping every waypoint; results in `selected`'s order.
pub fn evaluate_pairs(
    inputs: &Inputs,
    selected: &[usize],
    finished: &(dyn Fn(&Task, &RunResult) -> crate::error::StudyResult<()> + Sync),
) -> crate::error::StudyResult<Vec<RunResult>> {
    let pairs = inputs.pairs();
    selected
        .par_iter()
        .map(|&i| -> crate::error::StudyResult<RunResult> {
            let (t, g) = pairs[i];
            let task = &inputs.tasks[t];
            let r = evaluate_run(&inputs.setup, task, &inputs.grasps[g])?;
            finished(task, &r)?;
            Ok(r)
        })
        .collect()
}

/// Every pair's run (in [`Inputs::pairs`] order) grouped by task, with each task's selection.
#[must_use]
pub fn outcomes(inputs: &Inputs, results: Vec<RunResult>, norm: Norm) -> Vec<TaskOutcome<'_>> {
    let mut it = results.into_iter();
    let mut out = Vec::with_capacity(inputs.tasks.len());
    let setup = &inputs.setup;
    let clearance = setup.scene.has_gripper.then(|| TableClearance::new(setup));
    for task in &inputs.tasks {
        let runs: Vec<RunResult> = it.by_ref().take(inputs.grasps.len()).collect();
        let marks =
            runs.par_iter().zip(&inputs.grasps).map(|(r, g)| run_mark(setup, clearance.as_ref(), task, g, r)).collect();
        let numbers: Vec<usize> = runs.iter().map(|r| r.grasp).collect();
        let values: Vec<Option<Values>> = runs.iter().map(|r| objectives(r, norm)).collect();
        let selection = select(&numbers, &values);
        out.push(TaskOutcome { task, runs, marks, selection });
    }
    out
}
