//! One (task, grasp) executed in the rapier world: start -> pre-grasp (joint
//! space) -> straight descent -> grasp (the object is fixed to the hand where it
//! actually is; the controller's model becomes arm + object) -> the task ->
//! release -> straight retreat. A computed-torque controller tracks the joint
//! references of [`crate::sim::references`]; every step is logged and compared
//! with the analytic core.

use serde::Serialize;

use crate::control::ComputedTorque;
use crate::dynamics::rnea;
use crate::engine::{FingerSpec, Props, SimWorld, WorldOptions};
use crate::error::Error;
use crate::model::{Chain, Data};
use crate::pipeline::feasibility::{check_grasp_geometry, TableClearance};
use crate::pipeline::{interrupt, IkFailure, PlanFailure, Setup};
use crate::planning::{Grasp, GraspModel, GraspPath, Task};
use crate::sim::grip::{FingerMode, FrictionGrip, FrictionSettings, GripStep};
use crate::sim::references::{references, Reference, References};
use crate::spatial::Pose;

/// Settings of a simulated run.
#[derive(Clone, Copy, Debug)]
pub struct SimOptions {
    /// The rapier world's settings.
    pub world: WorldOptions,
    /// Joint tracking error (rad) beyond which the run stops as `diverged`; default 0.2.
    pub divergence_bound: f64,
    /// Final object position error (m) beyond which the run is `misplaced`; default 0.01.
    pub placement_tolerance: f64,
    /// Negative control: the controller's model ignores the grasped object.
    pub ignore_payload: bool,
    /// Settings of the friction grasp (`[gripper] model = "friction"`).
    pub friction: FrictionSettings,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            world: WorldOptions::default(),
            divergence_bound: 0.2,
            placement_tolerance: 0.01,
            ignore_payload: false,
            friction: FrictionSettings::default(),
        }
    }
}

/// How a simulated run ended.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum SimStatus {
    /// Tracked, placed within tolerance, never saturated.
    Ok,
    /// The references could not be planned.
    IkFailed(IkFailure),
    /// Some torque commands hit the URDF effort limits (the run went on).
    Saturated {
        /// Steps with at least one saturated joint (`saturated_steps` in JSON: the
        /// summary's own `steps` counts all steps).
        #[serde(rename = "saturated_steps")]
        steps: usize,
        /// Time of the first (s).
        first_time: f64,
        /// The first joint saturated then.
        joint: String,
    },
    /// Tracking error beyond the bound: the run was stopped there.
    Diverged {
        /// When (s).
        time: f64,
        /// The joint with the largest error.
        joint: String,
        /// Its error (rad).
        error: f64,
    },
    /// The object ended farther than the tolerance from its place target.
    Misplaced {
        /// Distance from the target (m).
        error: f64,
    },
    /// Friction grasp: the object moved in the hand beyond the thresholds
    /// ([`FrictionSettings::slip_mm`], [`FrictionSettings::slip_deg`]) but stayed in it.
    Slipped {
        /// When it first went beyond them (s).
        time: f64,
        /// Largest translation in the hand (mm).
        max_mm: f64,
        /// Largest rotation in the hand (deg).
        max_deg: f64,
    },
    /// Friction grasp: the object left the hand (moved beyond
    /// [`FrictionSettings::drop_mm`] or lost a pad's contact).
    Dropped {
        /// When (s).
        time: f64,
    },
    /// Stopped by Ctrl-C before it finished (nothing of it is written).
    Interrupted,
    /// Not simulated: the scene's gripper cannot take this grasp (the check
    /// `pareto` makes first: its opening, a part inside the object or the
    /// table, pads that touch nothing).
    Infeasible {
        /// The check's reason, as `pareto` words it.
        reason: String,
    },
}

impl From<PlanFailure> for SimStatus {
    fn from(f: PlanFailure) -> SimStatus {
        match f {
            PlanFailure::Ik(f) => SimStatus::IkFailed(f),
            PlanFailure::Interrupted => SimStatus::Interrupted,
        }
    }
}

impl SimStatus {
    /// The status's name in reports.
    #[must_use]
    pub fn label(&self) -> &'static str {
        match self {
            SimStatus::Ok => "ok",
            SimStatus::IkFailed(_) => "ik_failed",
            SimStatus::Saturated { .. } => "saturated",
            SimStatus::Diverged { .. } => "diverged",
            SimStatus::Misplaced { .. } => "misplaced",
            SimStatus::Slipped { .. } => "slipped",
            SimStatus::Dropped { .. } => "dropped",
            SimStatus::Interrupted => "interrupted",
            SimStatus::Infeasible { .. } => "infeasible",
        }
    }
}

/// One control step.
#[derive(Clone, Debug)]
pub struct StepLog {
    /// Simulation time at the start of the step (s).
    pub t: f64,
    /// Index into [`SimResult::phases`].
    pub phase: usize,
    /// Whether the object is held.
    pub attached: bool,
    /// Joint positions before the step.
    pub q: Vec<f64>,
    /// Joint velocities before the step.
    pub v: Vec<f64>,
    /// Reference positions.
    pub q_ref: Vec<f64>,
    /// Reference velocities.
    pub v_ref: Vec<f64>,
    /// Reference accelerations.
    pub a_ref: Vec<f64>,
    /// Torque applied to the plant (after saturation).
    pub tau: Vec<f64>,
    /// Analytic inverse dynamics on the planned trajectory, `RNEA(q_ref, v_ref, a_ref)` of the controller's model.
    pub tau_ff: Vec<f64>,
    /// The object's pose after the step.
    pub base_from_object: Pose,
    /// The friction grasp's fingers, pad forces and slip (friction model only).
    pub grip: Option<GripStep>,
}

/// Per-run comparison of the simulation with the analytic core.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct SimSummary {
    /// Task name.
    pub task: String,
    /// Grasp number.
    pub grasp: usize,
    /// The grasp's label (`paper 3`, a dense label, a candidate file's id).
    pub label: String,
    /// How the run ended.
    #[serde(flatten)]
    pub status: SimStatus,
    /// Steps simulated.
    pub steps: usize,
    /// Time step (s).
    pub dt: f64,
    /// max_k,i |q_i − q_ref,i| (rad).
    pub max_tracking_error: f64,
    /// Largest distance of the object from its planned path during the task (m).
    pub max_object_error: f64,
    /// Distance of the object from its place target at the end (m).
    pub final_object_error: f64,
    /// Per joint: RMS of |τ_applied − τ_ff| (N·m).
    pub rms_tau_diff: Vec<f64>,
    /// Per joint: max of |τ_applied − τ_ff| (N·m).
    pub max_tau_diff: Vec<f64>,
    /// Per joint: the RMS difference relative to the joint's RMS torque.
    pub rel_rms_tau_diff: Vec<f64>,
    /// Steps with a saturated joint.
    pub saturation_steps: usize,
    /// Replay check on every step but attach and release: max |RNEA(q_k, v_k, (v_{k+1} − v_k)/dt) − τ_k| (N·m).
    pub replay_max: f64,
    /// RMS of the same residual.
    pub replay_rms: f64,
    /// Object pose in the tool frame at the grasp, as it actually was.
    pub grasp_offset: [f64; 3],
    /// How the object was held.
    pub grasp_model: GraspModel,
    /// Friction grasp: largest translation of the object in the hand during the task (mm).
    pub max_slip_mm: Option<f64>,
    /// Friction grasp: largest rotation of the object in the hand during the task (deg).
    pub max_slip_deg: Option<f64>,
    /// Friction grasp: the analytic grip margin of the run, when the study
    /// computed it ([`SimSummary::compare_grip`]).
    #[serde(default)]
    pub grip_margin: Option<f64>,
    /// Friction grasp: whether the simulated hold or slip is what the grip
    /// margin predicts (`None`: not comparable, see [`crate::sim::GripAgreement`]).
    #[serde(default)]
    pub grip_agrees: Option<bool>,
}

impl SimSummary {
    /// The summary of a run of `grasp` on `task` before its first step.
    fn before(setup: &Setup, task: &Task, grasp: &Grasp, dt: f64) -> SimSummary {
        SimSummary {
            task: task.name.clone(),
            grasp: grasp.number,
            label: grasp.label.clone(),
            status: SimStatus::Ok,
            steps: 0,
            dt,
            max_tracking_error: 0.0,
            max_object_error: 0.0,
            final_object_error: f64::NAN,
            rms_tau_diff: vec![],
            max_tau_diff: vec![],
            rel_rms_tau_diff: vec![],
            saturation_steps: 0,
            replay_max: 0.0,
            replay_rms: 0.0,
            grasp_offset: [f64::NAN; 3],
            grasp_model: setup.scene.gripper.model,
            max_slip_mm: None,
            max_slip_deg: None,
            grip_margin: None,
            grip_agrees: None,
        }
    }

    /// Set the run's analytic grip margin (a friction grasp's; other runs keep
    /// `None`) and whether the simulation agrees with its prediction.
    pub fn compare_grip(&mut self, margin: Option<f64>) {
        self.grip_margin = margin.filter(|_| self.grasp_model == GraspModel::Friction);
        self.grip_agrees = self.grip_margin.and_then(|m| crate::sim::GripAgreement::verdict(m, self));
    }

    /// Whether the run has figures: an `ik_failed` or `infeasible` run never
    /// ran, and an interrupted one keeps only how many steps it took (its
    /// figures would be of part of the run), so the reports leave them empty, not 0.
    #[must_use]
    pub fn ran(&self) -> bool {
        self.steps > 0 && self.status != SimStatus::Interrupted
    }
}

/// A simulated run: its summary, phase names and per-step log.
pub struct SimResult {
    /// The comparison with the analytic core.
    pub summary: SimSummary,
    /// Phase names, indexed by [`StepLog::phase`].
    pub phases: Vec<String>,
    /// One entry per control step (empty when the run did not run or was interrupted).
    pub log: Vec<StepLog>,
    /// The arm's joint positions and velocities after the last logged step (each
    /// [`StepLog`] has them before its step), `None` when no step was logged.
    pub end: Option<(Vec<f64>, Vec<f64>)>,
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

/// The plant and the controller's model as the run goes: the arm alone, or
/// arm + object while it is held (the controller ignores it in the negative control).
struct Models {
    model: Chain,
    plant: Chain,
    dc: Data,
    dp: Data,
}

impl Models {
    fn new(model: Chain, plant: Chain) -> Models {
        let (dc, dp) = (Data::new(&model), Data::new(&plant));
        Models { model, plant, dc, dp }
    }
}

/// Running sums and extremes over the steps.
#[derive(Default)]
struct Tally {
    replay_sq: f64,
    replay_n: usize,
    first_saturation: Option<(f64, String)>,
}

/// [`simulate_run`] of a grasp the scene's gripper can take: with
/// `clearance` given (a scene with a `[gripper]`), a grasp that `pareto`'s
/// geometry check rejects ([`check_grasp_geometry`]) is not
/// simulated, and its status says why (`infeasible`): in the simulation the
/// pads do not collide with the table, and a welded grasp has no fingers, so
/// such a run would look held.
pub fn simulate_feasible(
    setup: &Setup,
    clearance: Option<&TableClearance>,
    task: &Task,
    grasp: &Grasp,
    opts: &SimOptions,
) -> Result<SimResult, Error> {
    if let Some(rejection) = clearance.and_then(|c| check_grasp_geometry(setup, c, grasp)) {
        let mut summary = SimSummary::before(setup, task, grasp, opts.world.dt);
        summary.status = SimStatus::Infeasible { reason: rejection.describe() };
        return Ok(SimResult { summary, phases: vec![], log: vec![], end: None });
    }
    simulate_run(setup, task, grasp, opts)
}

/// Simulate one run.
pub fn simulate_run(setup: &Setup, task: &Task, grasp: &Grasp, opts: &SimOptions) -> Result<SimResult, Error> {
    let dt = opts.world.dt;
    let mut summary = SimSummary::before(setup, task, grasp, dt);
    if interrupt::requested() {
        summary.status = SimStatus::Interrupted;
        return Ok(SimResult { summary, phases: vec![], log: vec![], end: None });
    }
    let refs = match references(setup, task, grasp, dt) {
        Ok(r) => r,
        Err(f) => {
            summary.status = f.into();
            return Ok(SimResult { summary, phases: vec![], log: vec![], end: None });
        }
    };
    let mut run = Runner::new(setup, task, grasp, opts, &refs)?;
    let mut log = Vec::with_capacity(refs.steps.len());
    for (k, r) in refs.steps.iter().enumerate() {
        if k == refs.steps.len() / 2 {
            interrupt::test_point("mid_simulation");
        }
        if k % 100 == 0 && interrupt::requested() {
            // The figures so far are of part of the run: none are kept, only how far it got.
            let mut summary = SimSummary::before(setup, task, grasp, dt);
            summary.status = SimStatus::Interrupted;
            summary.steps = k;
            return Ok(SimResult { summary, phases: refs.phases, log: vec![], end: None });
        }
        run.events(k, &mut summary)?;
        let (step, error) = run.step(k, r, &mut summary);
        log.push(step);
        if let Some(status) = error {
            summary.status = status;
            break;
        }
    }
    finish(&mut summary, &log, &run, opts);
    let end = (!log.is_empty()).then(|| run.sim.state());
    Ok(SimResult { summary, phases: refs.phases, log, end })
}

/// The scene's table and object as the engine takes them (the object where the
/// scene puts it), with the fingers of a friction grasp.
#[must_use]
pub fn scene_props(setup: &Setup, fingers: Option<FingerSpec>) -> Props {
    Props { table: setup.scene.table.clone(), object: setup.scene.object.clone(), fingers }
}

/// The state of one simulated run between steps.
struct Runner<'a> {
    setup: &'a Setup,
    opts: &'a SimOptions,
    refs: &'a References,
    sim: SimWorld,
    ctrl: ComputedTorque,
    models: Models,
    path: GraspPath<'a>,
    place_target: Pose,
    tally: Tally,
    /// The friction grasp (`None`: the object is fixed to the hand).
    grip: Option<FrictionGrip>,
}

impl<'a> Runner<'a> {
    fn new(
        setup: &'a Setup,
        task: &'a Task,
        grasp: &Grasp,
        opts: &'a SimOptions,
        refs: &'a References,
    ) -> Result<Self, Error> {
        let chain = &setup.chain;
        let o = &setup.scene.object;
        let grip = match setup.scene.gripper.model {
            GraspModel::Fixed => None,
            GraspModel::Friction => Some(FrictionGrip::new(setup, grasp, opts.friction)?),
        };
        let models = match &grip {
            None => Models::new(chain.clone(), chain.clone()),
            Some(g) => {
                let m = g.model(setup, [g.spec.open; 2], None)?;
                Models::new(m.clone(), m)
            }
        };
        let props = scene_props(setup, grip.as_ref().map(|g| g.spec.clone()));
        let path = GraspPath::new(task, o, grasp.object_from_grasp);
        let arm = grip.as_ref().map_or(chain, |g| &g.arm);
        Ok(Runner {
            setup,
            opts,
            refs,
            sim: SimWorld::new(arm, Some(&props), &setup.q_start, opts.world),
            ctrl: ComputedTorque { kp: setup.scene.controller.kp, kd: setup.scene.controller.kd },
            models,
            place_target: path.at(task.duration()).base_from_object,
            path,
            tally: Tally::default(),
            grip,
        })
    }

    /// What changes before step `k`: the pads touch the object from the descent
    /// on (they pass through it during the approach, phase 0); the hand takes the
    /// object at the grasp, the controller's model takes it at the task's start,
    /// and the hand lets it go at the release.
    fn events(&mut self, k: usize, summary: &mut SimSummary) -> Result<(), Error> {
        if k == self.refs.descent_start && self.grip.is_some() {
            self.sim.pads_touch(true);
        }
        if k == self.refs.grasp_start {
            self.attach(summary)?;
        }
        if k == self.refs.task_start {
            self.start_task(summary)?;
        }
        if k == self.refs.release_start {
            self.release()?;
        }
        Ok(())
    }

    /// The fingers' coordinates now.
    fn finger_coords(&self) -> [f64; 2] {
        let open = self.grip.as_ref().map_or(0.0, |g| g.spec.open);
        self.sim.finger_state().map_or([open; 2], |s| [s[0].0, s[1].0])
    }

    /// Friction grasp: at the task's start, take the object's pose in the hand as
    /// the slip reference and put the object into the controller's model.
    fn start_task(&mut self, summary: &mut SimSummary) -> Result<(), Error> {
        if self.grip.is_none() {
            return Ok(());
        }
        let (Some(tool), Some(obj)) = (tool_pose(self.setup, &self.sim), self.sim.object_pose()) else { return Ok(()) };
        let tool_from_object = tool.inverse() * obj;
        summary.grasp_offset = tool_from_object.translation.vector.into();
        let fingers = self.finger_coords();
        if let Some(g) = self.grip.as_mut() {
            g.tool_from_object0 = Some(tool_from_object);
            let plant = g.model(self.setup, fingers, Some(&tool_from_object))?;
            let model = if self.opts.ignore_payload { g.model(self.setup, fingers, None)? } else { plant.clone() };
            self.models = Models::new(model, plant);
        }
        Ok(())
    }

    /// Fix the object to the hand where it actually is; plant and controller models
    /// follow. Friction grasp: start closing the fingers.
    fn attach(&mut self, summary: &mut SimSummary) -> Result<(), Error> {
        if let Some(g) = self.grip.as_mut() {
            g.mode = FingerMode::Squeeze;
            return Ok(());
        }
        let chain = &self.setup.chain;
        let wrist = self.setup.tool_body;
        if let Some(wrist_from_object) = self.sim.attach_object(wrist) {
            let body_from_frame = chain.frames[self.setup.frame].body_from_frame;
            let tool_from_object = body_from_frame.inverse() * wrist_from_object;
            summary.grasp_offset = tool_from_object.translation.vector.into();
            let plant = chain.with_payload(&self.setup.payload(tool_from_object))?;
            let model = if self.opts.ignore_payload { chain.clone() } else { plant.clone() };
            self.models = Models::new(model, plant);
        }
        Ok(())
    }

    fn release(&mut self) -> Result<(), Error> {
        if self.grip.is_some() {
            let fingers = self.finger_coords();
            if let Some(g) = self.grip.as_mut() {
                g.mode = FingerMode::Open;
                let m = g.model(self.setup, fingers, None)?;
                self.models = Models::new(m.clone(), m);
            }
            return Ok(());
        }
        self.sim.release_object();
        self.models = Models::new(self.setup.chain.clone(), self.setup.chain.clone());
        Ok(())
    }

    /// One control step: command, apply, advance, check. Returns the log entry
    /// and the status that stops the run, if any.
    fn step(&mut self, k: usize, r: &Reference, summary: &mut SimSummary) -> (StepLog, Option<SimStatus>) {
        let dt = self.opts.world.dt;
        let t = k as f64 * dt;
        let chain = &self.setup.chain;
        let m = &mut self.models;
        let (q, v) = self.sim.state();
        let cmd = self.ctrl.command(&m.model, &mut m.dc, (&q, &v), (&r.q, &r.v, &r.a));
        let tau_ff = rnea(&m.model, &mut m.dc, &r.q, &r.v, &r.a).as_slice().to_vec();
        if cmd.saturated > 0 {
            summary.saturation_steps += 1;
            if self.tally.first_saturation.is_none() {
                let j = cmd.tau.iter().zip(&chain.bodies).position(|(t, b)| t.abs() >= b.limit.effort).unwrap_or(0);
                self.tally.first_saturation = Some((t, chain.bodies[j].joint_name.clone()));
            }
        }
        self.sim.set_torques(&cmd.tau);
        let fingers = self.grip.as_ref().map(|g| g.actuate(&mut self.sim));
        self.sim.step();
        let obj = self.sim.object_pose().unwrap_or(self.setup.scene.object.base_from_object);
        let grip = match (fingers, tool_pose(self.setup, &self.sim)) {
            (Some(d), Some(tool)) => {
                let pads = self.sim.pad_forces();
                let in_task = self.refs.in_task(k);
                let (slip_mm, slip_deg) = match self.grip.as_mut() {
                    Some(g) if in_task => g.track(t + dt, &(tool.inverse() * obj), &pads),
                    _ => (0.0, 0.0),
                };
                Some(GripStep { fingers: d, pads, slip_mm, slip_deg })
            }
            _ => None,
        };
        // Replay on every step but the two where the hand's mass changes (grasp,
        // release): the arm touches nothing (no arm colliders) and the held object
        // is disabled. A friction grasp's pads touch the object: no replay.
        if self.grip.is_none() && k != self.refs.grasp_start && k != self.refs.release_start {
            let (_, v1) = self.sim.state();
            let a: Vec<f64> = v1.iter().zip(&v).map(|(x, y)| (x - y) / dt).collect();
            let res = (rnea(&m.plant, &mut m.dp, &q, &v, &a).as_slice().iter().zip(&cmd.tau))
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            summary.replay_max = summary.replay_max.max(res);
            self.tally.replay_sq += res * res;
            self.tally.replay_n += 1;
        }
        // The largest |q - q_ref| and its joint; a NaN (a plant or reference gone
        // non-finite) is the largest of all, so that it is a divergence, not skipped.
        let (err, j) =
            q.iter().zip(&r.q).map(|(a, b)| (a - b).abs()).enumerate().fold((0.0, 0), |m: (f64, usize), (i, e)| {
                if e > m.0 || (e.is_nan() && !m.0.is_nan()) {
                    (e, i)
                } else {
                    m
                }
            });
        summary.max_tracking_error = summary.max_tracking_error.max(err);
        if self.refs.in_task(k) {
            // `obj` is the pose after the step: the plan at the step's end.
            let planned = self.path.at(t + dt - self.refs.task_start as f64 * dt).base_from_object;
            summary.max_object_error =
                summary.max_object_error.max((obj.translation.vector - planned.translation.vector).norm());
        }
        let diverged = (err > self.opts.divergence_bound || !err.is_finite()).then(|| SimStatus::Diverged {
            time: t,
            joint: chain.bodies[j].joint_name.clone(),
            error: err,
        });
        let log = StepLog {
            t,
            phase: r.phase,
            attached: self.sim.attached(),
            q,
            v,
            q_ref: r.q.clone(),
            v_ref: r.v.clone(),
            a_ref: r.a.clone(),
            tau: cmd.tau,
            tau_ff,
            base_from_object: obj,
            grip,
        };
        (log, diverged)
    }
}

/// The tool frame in the simulated world.
fn tool_pose(setup: &Setup, sim: &SimWorld) -> Option<Pose> {
    let f = &setup.chain.frames[setup.frame];
    let body = setup.tool_body;
    Some(sim.body_pose(body)? * f.body_from_frame)
}

/// The per-joint torque differences, the replay RMS, where the object ended and the final status.
fn finish(summary: &mut SimSummary, log: &[StepLog], run: &Runner, opts: &SimOptions) {
    summary.steps = log.len();
    summary.replay_rms = (run.tally.replay_sq / run.tally.replay_n.max(1) as f64).sqrt();
    if let Some(g) = &run.grip {
        summary.replay_max = f64::NAN;
        summary.replay_rms = f64::NAN;
        summary.max_slip_mm = Some(g.max_slip.0);
        summary.max_slip_deg = Some(g.max_slip.1);
    }
    for i in 0..run.setup.chain.nv() {
        let diff: Vec<f64> = log.iter().map(|s| s.tau[i] - s.tau_ff[i]).collect();
        let applied: Vec<f64> = log.iter().map(|s| s.tau[i]).collect();
        let r = rms(&diff);
        summary.rms_tau_diff.push(r);
        summary.max_tau_diff.push(diff.iter().fold(0.0, |m: f64, x| m.max(x.abs())));
        summary.rel_rms_tau_diff.push(r / rms(&applied).max(1e-12));
    }
    let final_obj = log.last().map_or(run.setup.scene.object.base_from_object, |s| s.base_from_object);
    summary.final_object_error = (final_obj.translation.vector - run.place_target.translation.vector).norm();
    let grip_status = run.grip.as_ref().and_then(|g| match (g.dropped_at, g.slipped_at) {
        (Some(time), _) => Some(SimStatus::Dropped { time }),
        (None, Some(time)) => Some(SimStatus::Slipped { time, max_mm: g.max_slip.0, max_deg: g.max_slip.1 }),
        _ => None,
    });
    if summary.status == SimStatus::Ok {
        if let Some(s) = grip_status {
            summary.status = s;
        } else if summary.final_object_error > opts.placement_tolerance {
            summary.status = SimStatus::Misplaced { error: summary.final_object_error };
        } else if let Some((first_time, joint)) = run.tally.first_saturation.clone() {
            summary.status = SimStatus::Saturated { steps: summary.saturation_steps, first_time, joint };
        }
    }
}

/// Applied and analytic torques of a run, every `stride`-th step (for figures).
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct TorqueTrace {
    /// Task name.
    pub task: String,
    /// Grasp number.
    pub grasp: usize,
    /// Times (s).
    pub t: Vec<f64>,
    /// Per joint: applied torque at those times (N·m).
    pub applied: Vec<Vec<f64>>,
    /// Per joint: analytic feed-forward torque at those times (N·m).
    pub analytic: Vec<Vec<f64>>,
}

impl SimResult {
    /// The torques of every `stride`-th step.
    #[must_use]
    pub fn torque_trace(&self, stride: usize) -> TorqueTrace {
        let n = self.log.first().map_or(0, |s| s.tau.len());
        let every = || self.log.iter().step_by(stride.max(1));
        TorqueTrace {
            task: self.summary.task.clone(),
            grasp: self.summary.grasp,
            t: every().map(|s| s.t).collect(),
            applied: (0..n).map(|i| every().map(|s| s.tau[i]).collect()).collect(),
            analytic: (0..n).map(|i| every().map(|s| s.tau_ff[i]).collect()).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::crba;
    use crate::kinematics::frame_placement;
    use crate::planning::Scene;

    /// The shipped scene `scenes/<name>.toml` and the paper's task 1.
    fn scene_and_task1(name: &str) -> (Setup, Task) {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let scene = Scene::from_file(&dir.join(format!("scenes/{name}.toml"))).unwrap();
        (Setup::new(scene, None).unwrap(), Task::from_file(&dir.join("tasks/task1.toml")).unwrap())
    }

    /// While the hand holds the box by friction, the controller's model is the
    /// arm and fingers where the simulation has them plus the box where it is in
    /// the hand. Checked at the task's first step (the fingers closed on the box,
    /// the object just put into the model) by the kinetic energy of joint
    /// velocities `v` (each joint, and each pair, for the off-diagonal entries):
    /// `vᵀ M v` of the model against rapier's multibody mass matrix (arm and
    /// fingers; the box is a free body there) plus the box's `m |ċ|² + ωᵀ I ω`,
    /// its velocities from central differences of its pose carried by the tool
    /// (forward kinematics alone): 4e-11 of the largest entry. A model with the
    /// fingers closed to nothing (coordinates 0) is 5.2e-4 off.
    #[test]
    fn the_held_box_and_the_closed_fingers_are_in_the_controllers_model() {
        let (setup, task) = scene_and_task1("paper_friction");
        let grasp = &setup.scene.grasps[4];
        let opts = SimOptions::default();
        let refs = references(&setup, &task, grasp, opts.world.dt).unwrap();
        let mut run = Runner::new(&setup, &task, grasp, &opts, &refs).unwrap();
        let mut summary = SimSummary::before(&setup, &task, grasp, opts.world.dt);
        for (k, r) in refs.steps.iter().enumerate().take(refs.task_start) {
            run.events(k, &mut summary).unwrap();
            assert_eq!(run.step(k, r, &mut summary).1, None, "step {k}");
        }
        run.events(refs.task_start, &mut summary).unwrap();
        let (q, _) = run.sim.state();
        let fingers = run.sim.finger_state().unwrap().map(|(d, _)| d);
        assert!(fingers.iter().all(|d| (0.07..0.08).contains(d)), "closed on the 0.15 m box: {fingers:?}");
        let model = &run.models.model;
        let ours = crba(model, &mut Data::new(model), &q).clone();
        let rapier = run.sim.mass_matrix().unwrap();
        let o = &setup.scene.object;
        let tool = tool_pose(&setup, &run.sim).unwrap();
        let tool_from_com = tool.inverse() * run.sim.object_pose().unwrap() * o.object_from_com();
        let mut data = Data::new(&setup.chain);
        let mut com_at = |q: &[f64]| frame_placement(&setup.chain, &mut data, q, setup.frame) * tool_from_com;
        let r = com_at(&q).rotation;
        let inertia = r.matrix() * o.inertia_com * r.matrix().transpose();
        let n = q.len();
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in i..n {
                let mut v = vec![0.0; n];
                v[i] += 1.0;
                v[j] += 1.0;
                let eps = 1e-6;
                let at = |s: f64| q.iter().zip(&v).map(|(q, v)| q + s * v).collect::<Vec<f64>>();
                let (plus, minus) = (com_at(&at(eps)), com_at(&at(-eps)));
                let c_dot = (plus.translation.vector - minus.translation.vector) / (2.0 * eps);
                // The turn from minus to plus, 2 eps |omega| rad, from its skew part (an
                // angle from the trace is acos near 1, imprecise this small).
                let m = (plus.rotation * minus.rotation.inverse()).into_inner();
                let omega = nalgebra::Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)])
                    / (4.0 * eps);
                let v = nalgebra::DVector::from_vec(v);
                let object = o.mass * c_dot.norm_squared() + omega.dot(&(inertia * omega));
                let want = (v.transpose() * &rapier * &v)[0] + object;
                let got = (v.transpose() * &ours * &v)[0];
                worst = worst.max((got - want).abs());
            }
        }
        let rel = worst / ours.amax();
        eprintln!("the controller's model against rapier's and the box's: {rel:e} of its largest entry");
        assert!(rel <= 1e-9, "the controller's model is {rel:e} of its largest entry off");
    }

    /// A joint whose tracking error is NaN (here its reference, at the first
    /// step) makes the step a divergence naming that joint, though every other
    /// joint is on its reference: a NaN compares false with everything, so a
    /// plain "largest error" would pass over it and the run go on as `ok`.
    #[test]
    fn a_nan_tracking_error_is_a_divergence_at_its_joint() {
        let (setup, task) = scene_and_task1("paper");
        let grasp = &setup.scene.grasps[3];
        let opts = SimOptions::default();
        let refs = references(&setup, &task, grasp, opts.world.dt).unwrap();
        let mut run = Runner::new(&setup, &task, grasp, &opts, &refs).unwrap();
        let mut summary = SimSummary::before(&setup, &task, grasp, opts.world.dt);
        let mut bad = refs.steps[0].clone();
        bad.q[2] = f64::NAN;
        run.events(0, &mut summary).unwrap();
        let (_, status) = run.step(0, &bad, &mut summary);
        match status {
            Some(SimStatus::Diverged { time, joint, error }) => {
                assert_eq!((time, joint.as_str()), (0.0, setup.chain.bodies[2].joint_name.as_str()));
                assert!(error.is_nan(), "{error}");
            }
            other => panic!("a NaN reference at joint 2 gave {other:?}"),
        }
    }
}
