//! Inverse kinematics for a redundant arm.
//!
//! - [`solve_pose`]: damped least squares to one pose (pre-grasp, grasp),
//!   with a null-space pull towards a rest posture and joint limits clamped.
//! - [`follow_path`]: the redundancy-resolution flow along a time-parametrised
//!   path, `q̇ = J⁺(ẋ_d + K e) + N k₀ (q_rest − q)` (J⁺ = Jᵀ(JJᵀ)⁻¹, N = 𝟙 − J⁺J),
//!   advanced between waypoints by RK4 ([`Integrator::Rk4`], the reference) or a
//!   Taylor predictor ([`Integrator::Taylor`], for screening many candidates),
//!   and Newton-corrected at each one. The returned `v = J⁺ẋ_d + N z` and
//!   `a = d v/dt` (z = k₀ w(t) (q_rest − q), w the path's speed profile, see
//!   [`PathTarget::null_space_weight`]; J̇ analytic) are the exact first and
//!   second time derivatives of that flow, so they agree with finite differences of q.
//!   The per-waypoint loop works on 6 x 6 stack matrices and preallocated buffers.
//!
//! Errors and twists are LOCAL_WORLD_ALIGNED: `e = [p_d − p; log(R_d Rᵀ)]`.

use std::ops::RangeInclusive;

use nalgebra::{Cholesky, Matrix6, Matrix6xX, Vector3, Vector6};

use crate::kinematics::fk::{placement_after_fk, update_placements};
use crate::kinematics::jacobian::{jacobian_after_fk, jacobian_time_variation_lwa, ReferenceFrame};
use crate::model::Chain;
use crate::model::Data;
use crate::spatial::{log_so3, Pose};

/// Convergence thresholds: position (m) and orientation (rad) at every waypoint.
pub const TOL_POSITION: f64 = 1e-6;
/// Convergence threshold on orientation (rad).
pub const TOL_ORIENTATION: f64 = 1e-6;
/// What the Newton corrections aim for (well inside the thresholds).
const TARGET: f64 = 1e-12;

/// Pose error `[p_d − p; log(R_d Rᵀ)]` of `current` w.r.t. `target` (base axes).
#[must_use]
pub fn pose_error(current: &Pose, target: &Pose) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = log_so3(&(target.rotation.matrix() * current.rotation.matrix().transpose()));
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

fn error_norms(e: &Vector6<f64>) -> (f64, f64) {
    (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
}

/// Result of an IK solve.
#[derive(Clone, Debug, PartialEq)]
pub struct IkSolution {
    /// The posture reached.
    pub q: Vec<f64>,
    /// Within [`TOL_POSITION`] and [`TOL_ORIENTATION`].
    pub converged: bool,
    /// Iterations used.
    pub iterations: usize,
    /// Remaining position error (m).
    pub position_error: f64,
    /// Remaining orientation error (rad).
    pub orientation_error: f64,
}

/// `JJᵀ` (6 x 6, on the stack) as a sum of column outer products, one
/// triangle computed and mirrored (`j_r j_s = j_s j_r` exactly, so the result is
/// the full product's to the last bit).
fn jjt(j: &Matrix6xX<f64>) -> Matrix6<f64> {
    let mut a = Matrix6::zeros();
    for c in j.column_iter() {
        for s in 0..6 {
            for r in s..6 {
                a[(r, s)] += c[r] * c[s];
            }
        }
    }
    for s in 0..6 {
        for r in s + 1..6 {
            a[(s, r)] = a[(r, s)];
        }
    }
    a
}

/// nalgebra's 6 x 6 Cholesky factor, on the stack.
type Chol6 = Cholesky<f64, nalgebra::U6>;

/// Cholesky factor of `JJᵀ`; `None` if it is singular.
fn jjt_cholesky(j: &Matrix6xX<f64>) -> Option<Chol6> {
    Cholesky::new(jjt(j))
}

/// `out = Jᵀ y`.
fn jt_mul(j: &Matrix6xX<f64>, y: &Vector6<f64>, out: &mut [f64]) {
    for (o, c) in out.iter_mut().zip(j.column_iter()) {
        *o = c.dot(y);
    }
}

/// `J x`.
fn j_mul(j: &Matrix6xX<f64>, x: &[f64]) -> Vector6<f64> {
    let mut s = Vector6::zeros();
    for (c, xi) in j.column_iter().zip(x) {
        s += c * *xi;
    }
    s
}

/// The minimum-norm solution `dq = J⁺ r = Jᵀ(JJᵀ)⁻¹ r` added to `q`.
fn add_pinv_times(j: &Matrix6xX<f64>, chol: &Chol6, r: &Vector6<f64>, q: &mut [f64]) {
    let y = chol.solve(r);
    for (x, c) in q.iter_mut().zip(j.column_iter()) {
        *x += c.dot(&y);
    }
}

fn clamp_to_limits(chain: &Chain, q: &mut [f64], margin: f64) {
    for (x, b) in q.iter_mut().zip(&chain.bodies) {
        if b.limit.lower.is_finite() && b.limit.upper.is_finite() {
            *x = x.clamp(b.limit.lower + margin, b.limit.upper - margin);
        }
    }
}

/// Damped-least-squares IK to `target` for `frame`, from `q_init`, pulled
/// towards `q_rest` in the null space; joints are kept 1e-3 rad inside their limits.
/// The damping fades as the error shrinks so the last steps are Gauss-Newton.
#[must_use]
pub fn solve_pose(
    chain: &Chain,
    data: &mut Data,
    frame: usize,
    target: &Pose,
    q_init: &[f64],
    q_rest: &[f64],
    max_iterations: usize,
) -> IkSolution {
    let n = chain.nv();
    let mut q = q_init.to_vec();
    let (mut dq, mut pull) = (vec![0.0; n], vec![0.0; n]);
    clamp_to_limits(chain, &mut q, 1e-3);
    let mut last = (f64::INFINITY, f64::INFINITY);
    for it in 0..=max_iterations {
        update_placements(chain, data, &q);
        let e = pose_error(&placement_after_fk(chain, data, frame), target);
        let (ep, eo) = error_norms(&e);
        last = (ep, eo);
        if ep <= TARGET && eo <= TARGET {
            return IkSolution { q, converged: true, iterations: it, position_error: ep, orientation_error: eo };
        }
        if it == max_iterations {
            break;
        }
        jacobian_after_fk(chain, data, frame, ReferenceFrame::LocalWorldAligned);
        let j = &data.jacobian;
        let enorm = e.norm();
        let lambda2 = if enorm > 1e-3 { 1e-4 } else { 1e-12 };
        let jj = jjt(j);
        let Some(chol) = Cholesky::new(jj + Matrix6::identity() * lambda2) else { break };
        dq.fill(0.0);
        add_pinv_times(j, &chol, &e, &mut dq);
        if enorm > 1e-4 {
            // Null-space pull N·0.1(q_rest − q) = p − J⁺(J p).
            if let Some(exact) = Cholesky::new(jj) {
                for ((p, x), r) in pull.iter_mut().zip(&q).zip(q_rest) {
                    *p = 0.1 * (r - x);
                }
                let jp = -j_mul(j, &pull);
                add_pinv_times(j, &exact, &jp, &mut pull);
                for (d, p) in dq.iter_mut().zip(&pull) {
                    *d += p;
                }
            }
        }
        let step = dq.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let scale = if step > 0.2 { 0.2 / step } else { 1.0 };
        for (x, d) in q.iter_mut().zip(&dq) {
            *x += scale * d;
        }
        clamp_to_limits(chain, &mut q, 1e-3);
    }
    let converged = last.0 <= TOL_POSITION && last.1 <= TOL_ORIENTATION;
    IkSolution { q, converged, iterations: max_iterations, position_error: last.0, orientation_error: last.1 }
}

/// The `k`-th point (k ≥ 1) of the Halton sequence in base `b`, in (0, 1).
fn halton(mut k: usize, b: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= b as f64;
        r += f * (k % b) as f64;
        k /= b;
    }
    r
}

/// [`solve_pose`] from `q_init`, and if that fails, from up to `restarts` more
/// seeds spread over the joint ranges (a Halton sequence, so the same every run).
/// Among the seeds that converge, the solution closest to `q_rest` wins (a tie,
/// within [`TIE_DISTANCE`], goes to the larger [`limit_margin`]); if none
/// does, the attempt with the smallest remaining error is returned.
#[must_use]
pub fn solve_pose_with_restarts(
    chain: &Chain,
    data: &mut Data,
    frame: usize,
    target: &Pose,
    q_init: &[f64],
    q_rest: &[f64],
    settings: &IkSettings,
) -> IkSolution {
    let first = solve_pose(chain, data, frame, target, q_init, q_rest, settings.max_iterations);
    if first.converged {
        return first;
    }
    let problem = PoseProblem { chain, frame, target, q_rest, max_iterations: settings.max_iterations };
    problem.solve_from_seeds(data, 1..=settings.restarts, first)
}

/// One pose to solve for, from many seeds.
struct PoseProblem<'a> {
    chain: &'a Chain,
    frame: usize,
    target: &'a Pose,
    q_rest: &'a [f64],
    max_iterations: usize,
}

impl PoseProblem<'_> {
    /// [`solve_pose`] from the Halton seeds numbered `seeds` over the joint
    /// ranges, after `closest`, an attempt that did not converge: the
    /// converged solution closest to `q_rest`, else the attempt with the
    /// smallest remaining error.
    fn solve_from_seeds(&self, data: &mut Data, seeds: RangeInclusive<usize>, mut closest: IkSolution) -> IkSolution {
        const PRIMES: [usize; 10] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29];
        let mut best: Option<IkSolution> = None;
        for k in seeds {
            let seed: Vec<f64> = self
                .chain
                .bodies
                .iter()
                .enumerate()
                .map(|(i, b)| {
                    let (lo, hi) = if b.limit.lower.is_finite() && b.limit.upper.is_finite() {
                        (b.limit.lower, b.limit.upper)
                    } else {
                        (-std::f64::consts::PI, std::f64::consts::PI)
                    };
                    lo + (hi - lo) * halton(k, PRIMES[i % PRIMES.len()])
                })
                .collect();
            let s = solve_pose(self.chain, data, self.frame, self.target, &seed, self.q_rest, self.max_iterations);
            if s.converged && best.as_ref().is_none_or(|b| self.better(&s.q, &b.q)) {
                best = Some(s);
            } else if !s.converged && best.is_none() {
                let err = |x: &IkSolution| x.position_error + x.orientation_error;
                if err(&s) < err(&closest) {
                    closest = s;
                }
            }
        }
        // None converged: report the attempt that came closest.
        best.unwrap_or(closest)
    }

    fn better(&self, a: &[f64], b: &[f64]) -> bool {
        prefer(self.chain, self.q_rest, a, b)
    }
}

/// Whether solution `a` beats solution `b`: nearer to `q_rest`; at the same
/// distance (within [`TIE_DISTANCE`]), farther from its nearest joint limit
/// ([`limit_margin`]).
#[must_use]
pub fn prefer(chain: &Chain, q_rest: &[f64], a: &[f64], b: &[f64]) -> bool {
    let dist = |q: &[f64]| q.iter().zip(q_rest).map(|(x, r)| (x - r) * (x - r)).sum::<f64>().sqrt();
    let (da, db) = (dist(a), dist(b));
    if (da - db).abs() > TIE_DISTANCE {
        return da < db;
    }
    limit_margin(chain, a) > limit_margin(chain, b)
}

/// Two solutions this close in their distance to the rest posture (rad, the
/// Euclidean norm over the joints) are a tie, broken by [`limit_margin`].
pub const TIE_DISTANCE: f64 = 1e-6;

/// The smallest distance of `q` from a joint limit, each as a fraction of its
/// joint's range (0 at a limit, 0.5 at mid-range; joints without limits count 0.5).
#[must_use]
pub fn limit_margin(chain: &Chain, q: &[f64]) -> f64 {
    chain
        .bodies
        .iter()
        .zip(q)
        .map(|(b, x)| {
            let (lo, hi) = (b.limit.lower, b.limit.upper);
            if lo.is_finite() && hi.is_finite() && hi > lo {
                ((x - lo).min(hi - x) / (hi - lo)).max(0.0)
            } else {
                0.5
            }
        })
        .fold(0.5, f64::min)
}

/// Seeds of the second, wider search when the configured restarts miss a pose
/// ([`solve_pose_or_diagnose`]).
pub const DIAGNOSTIC_SEEDS: usize = 64;

/// Why a pose was not reached, from [`solve_pose_or_diagnose`].
#[derive(Clone, Debug, PartialEq)]
pub enum IkDiagnosis {
    /// The target is farther from the first joint than the chain can stretch
    /// (the sum of its joint-to-joint distances and the frame's offset, plus
    /// every prismatic travel): no posture reaches it.
    OutOfReach {
        /// Distance of the target from the first joint's origin (m).
        distance: f64,
        /// The chain's reach bound (m).
        reach: f64,
    },
    /// Without joint limits the IK reaches it: the limits block it.
    LimitsBlock,
    /// Within reach, limits ignored, and still not found from [`DIAGNOSTIC_SEEDS`] seeds.
    NotFound,
}

impl IkDiagnosis {
    /// In words, for an `ik_failed` reason.
    #[must_use]
    pub fn describe(&self) -> String {
        match self {
            IkDiagnosis::OutOfReach { distance, reach } => format!(
                "unreachable: the target is {distance:.3} m from the first joint, beyond the arm's reach of at most {reach:.3} m"
            ),
            IkDiagnosis::LimitsBlock => format!(
                "a joint limit blocks it: the start posture and {DIAGNOSTIC_SEEDS} seeds miss it, and reach it with the limits lifted"
            ),
            IkDiagnosis::NotFound => format!(
                "not found: within reach, but neither the start posture nor {DIAGNOSTIC_SEEDS} seeds converge, even with the limits lifted"
            ),
        }
    }
}

/// The first joint's origin in the base frame and an upper bound on the
/// distance from it to `frame` over every posture (triangle inequality along
/// the chain; prismatic joints add their largest travel).
#[must_use]
pub fn reach_bound(chain: &Chain, frame: usize) -> (Vector3<f64>, f64) {
    let origin = chain.bodies.first().map_or_else(Vector3::zeros, |b| b.parent_from_joint.translation.vector);
    let mut reach = 0.0;
    for (i, b) in chain.bodies.iter().enumerate() {
        if i > 0 {
            reach += b.parent_from_joint.translation.vector.norm();
        }
        if b.is_prismatic() {
            reach += b.limit.lower.abs().max(b.limit.upper.abs());
        }
    }
    let f = &chain.frames[frame];
    if f.body.is_some() {
        reach += f.body_from_frame.translation.vector.norm();
    }
    (origin, reach)
}

/// [`solve_pose_with_restarts`], and when it misses: the target checked
/// against the chain's reach, then [`DIAGNOSTIC_SEEDS`] seeds (a pose found
/// there is returned as a solution: the configured restarts had missed a
/// reachable one), then the same with the joint limits lifted, which tells a
/// pose that the limits block from one not found.
pub fn solve_pose_or_diagnose(
    chain: &Chain,
    data: &mut Data,
    frame: usize,
    target: &Pose,
    q_init: &[f64],
    q_rest: &[f64],
    settings: &IkSettings,
) -> Result<IkSolution, (IkSolution, IkDiagnosis)> {
    let configured = solve_pose_with_restarts(chain, data, frame, target, q_init, q_rest, settings);
    if configured.converged {
        return Ok(configured);
    }
    let (origin, reach) = reach_bound(chain, frame);
    let distance = (target.translation.vector - origin).norm();
    if distance > reach {
        return Err((configured, IkDiagnosis::OutOfReach { distance, reach }));
    }
    // The seeds after the configured ones, up to DIAGNOSTIC_SEEDS.
    let problem = PoseProblem { chain, frame, target, q_rest, max_iterations: settings.max_iterations };
    let wide = problem.solve_from_seeds(data, settings.restarts + 1..=DIAGNOSTIC_SEEDS, configured);
    if wide.converged {
        return Ok(wide);
    }
    let mut free = chain.clone();
    for b in &mut free.bodies {
        b.limit.lower = f64::NEG_INFINITY;
        b.limit.upper = f64::INFINITY;
    }
    let mut free_data = Data::new(&free);
    let all_seeds = IkSettings { restarts: settings.restarts.max(DIAGNOSTIC_SEEDS), ..settings.clone() };
    let unlimited = solve_pose_with_restarts(&free, &mut free_data, frame, target, q_init, q_rest, &all_seeds);
    Err((wide, if unlimited.converged { IkDiagnosis::LimitsBlock } else { IkDiagnosis::NotFound }))
}

/// A desired frame motion at one time: pose, twist and its derivative, LOCAL_WORLD_ALIGNED.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    /// `base_from_frame`.
    pub pose: Pose,
    /// `[ṗ; ω]` (m/s, rad/s), base axes.
    pub twist: Vector6<f64>,
    /// `[p̈; ω̇]` (m/s², rad/s²), base axes.
    pub accel: Vector6<f64>,
}

/// A desired frame motion, evaluable at any time.
pub trait PathTarget {
    /// Pose, twist and acceleration at time `t` (s).
    fn target(&self, t: f64) -> PathPoint;

    /// Weight `w(t)` of the null-space pull and its derivative. Paths return
    /// `ṡ/ṡ_max` of their time law, so the pull (and with it v and a) vanishes
    /// where the path is at rest and joint motion joins holds continuously.
    fn null_space_weight(&self, _t: f64) -> (f64, f64) {
        (1.0, 0.0)
    }
}

/// Joint trajectory along a path: q, v, a at each waypoint, stored flat
/// (waypoint-major, `n` values each) so that a path solve allocates once.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointTrajectory {
    /// Joints per waypoint.
    pub n: usize,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// Remaining (position, orientation) error at each waypoint.
    pub residual: Vec<(f64, f64)>,
}

impl JointTrajectory {
    fn with_capacity(n: usize, waypoints: usize) -> Self {
        JointTrajectory {
            n,
            q: Vec::with_capacity(n * waypoints),
            v: Vec::with_capacity(n * waypoints),
            a: Vec::with_capacity(n * waypoints),
            residual: Vec::with_capacity(waypoints),
        }
    }

    /// Number of waypoints.
    #[must_use]
    pub fn len(&self) -> usize {
        self.residual.len()
    }

    #[must_use]
    /// No waypoints.
    pub fn is_empty(&self) -> bool {
        self.residual.is_empty()
    }

    #[must_use]
    /// Joint positions at waypoint `k`.
    pub fn q(&self, k: usize) -> &[f64] {
        &self.q[k * self.n..(k + 1) * self.n]
    }

    #[must_use]
    /// Joint velocities at waypoint `k`.
    pub fn v(&self, k: usize) -> &[f64] {
        &self.v[k * self.n..(k + 1) * self.n]
    }

    #[must_use]
    /// Joint accelerations at waypoint `k`.
    pub fn a(&self, k: usize) -> &[f64] {
        &self.a[k * self.n..(k + 1) * self.n]
    }

    /// The last posture, if any.
    #[must_use]
    pub fn last_q(&self) -> Option<&[f64]> {
        self.len().checked_sub(1).map(|k| self.q(k))
    }
}

/// Where path following stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct PathFailure {
    /// Waypoint index that did not converge.
    pub waypoint: usize,
    /// Remaining position error there (m).
    pub position_error: f64,
    /// Remaining orientation error there (rad).
    pub orientation_error: f64,
    /// Why.
    pub reason: String,
    /// The solve was stopped by [`FlowOptions::stop`], not by a failure.
    pub interrupted: bool,
}

/// How [`follow_path`] advances between waypoints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// RK4 on the flow with error feedback, `substeps` per interval (4 rate
    /// evaluations each). The reference.
    Rk4,
    /// Screening: a third-order Taylor predictor from the previous waypoints'
    /// exact v and a (jerk by a backward difference of a), then the same Newton
    /// projection. One Jacobian per Newton step; O(h³) per interval.
    Taylor,
}

/// Inverse-kinematics settings (a scene's `[ik]`).
#[derive(Clone, Debug, serde::Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct IkSettings {
    /// Null-space gain towards the rest posture along a path (1/s); default 1.
    pub null_space_gain: f64,
    /// Iterations allowed to reach a pose; default 500.
    pub max_iterations: usize,
    /// Extra seeds for a pose when the first does not converge; default 8.
    pub restarts: usize,
    /// RK4 substeps of the redundancy-resolution flow between waypoints; default 2.
    pub substeps: usize,
    /// `rk4` (reference, the default) or `taylor` (screening).
    pub integrator: Integrator,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings { null_space_gain: 1.0, max_iterations: 500, restarts: 8, substeps: 2, integrator: Integrator::Rk4 }
    }
}

impl IkSettings {
    /// The [`FlowOptions`] of these settings (error feedback at its default).
    #[must_use]
    pub fn flow_options(&self) -> FlowOptions {
        FlowOptions {
            null_space_gain: self.null_space_gain,
            substeps: self.substeps,
            integrator: self.integrator,
            ..FlowOptions::default()
        }
    }
}

/// Settings of [`follow_path`].
#[derive(Clone, Copy, Debug)]
pub struct FlowOptions {
    /// Null-space gain k₀ towards `q_rest` (1/s).
    pub null_space_gain: f64,
    /// Task-error feedback K (1/s) inside the integrated flow.
    pub error_gain: f64,
    /// RK4 substeps between waypoints.
    pub substeps: usize,
    /// How the flow is advanced between waypoints.
    pub integrator: Integrator,
    /// Asked at every waypoint; `true` stops the solve with an interrupted
    /// [`PathFailure`] (Ctrl-C in the CLI). Default: never.
    pub stop: Option<fn() -> bool>,
}

impl Default for FlowOptions {
    fn default() -> Self {
        FlowOptions { null_space_gain: 1.0, error_gain: 10.0, substeps: 2, integrator: Integrator::Rk4, stop: None }
    }
}

/// Buffers of one path solve, so the per-waypoint loop does not allocate.
struct Work {
    jdot: Matrix6xX<f64>,
    scratch: Vec<(Vector3<f64>, Vector3<f64>)>,
    z: Vec<f64>,
    c: Vec<f64>,
}

/// Where the flow is evaluated: posture, time and the path's target there.
#[derive(Clone, Copy)]
struct At<'a> {
    q: &'a [f64],
    t: f64,
    target: &'a PathPoint,
}

struct Flow<'a, T: PathTarget> {
    chain: &'a Chain,
    frame: usize,
    path: &'a T,
    q_rest: &'a [f64],
    opts: FlowOptions,
}

impl<T: PathTarget> Flow<'_, T> {
    /// `z = k₀ w(t) (q_rest − q)` into `out`.
    fn z(&self, q: &[f64], t: f64, out: &mut [f64]) {
        let k = self.opts.null_space_gain * self.path.null_space_weight(t).0;
        for ((o, x), r) in out.iter_mut().zip(q).zip(self.q_rest) {
            *o = k * (r - x);
        }
    }

    /// `q̇ = z + J⁺(ẋ_d + K e − J z)` of the flow at (q, t), with error feedback, into `out`.
    fn rate(&self, data: &mut Data, at: At, out: &mut [f64]) -> Option<()> {
        update_placements(self.chain, data, at.q);
        jacobian_after_fk(self.chain, data, self.frame, ReferenceFrame::LocalWorldAligned);
        let chol = jjt_cholesky(&data.jacobian)?;
        self.rate_after(data, &chol, at, out);
        Some(())
    }

    /// [`Self::rate`] with the placements, `J` and the factor of `JJᵀ` already at `at.q`.
    fn rate_after(&self, data: &Data, chol: &Chol6, at: At, out: &mut [f64]) {
        let e = pose_error(&placement_after_fk(self.chain, data, self.frame), &at.target.pose);
        self.z(at.q, at.t, out);
        let r = at.target.twist + e * self.opts.error_gain - j_mul(&data.jacobian, out);
        add_pinv_times(&data.jacobian, chol, &r, out);
    }

    /// Exact `v` and `a` of the flow (no feedback) at q, t:
    /// `v = z + J⁺(ẋ − J z)`; with `y = (JJᵀ)⁻¹(ẋ − J z)` and `c = ż + J̇ᵀ y`,
    /// `a = c + J⁺(ẍ − J̇ v − J c)` (the time derivative of v, J̇ analytic).
    ///
    /// `fk_current`: the placements in `data` are already at `at.q`. Returns the
    /// factor of `JJᵀ` there (with `data.jacobian` left there too).
    fn velocity_acceleration(
        &self,
        data: &mut Data,
        w: &mut Work,
        at: At,
        fk_current: bool,
        v: &mut [f64],
        a: &mut [f64],
    ) -> Option<Chol6> {
        let At { q, t, target } = at;
        let PathPoint { twist, accel, .. } = *target;
        if !fk_current {
            update_placements(self.chain, data, q);
        }
        jacobian_after_fk(self.chain, data, self.frame, ReferenceFrame::LocalWorldAligned);
        let j = &data.jacobian;
        let chol = jjt_cholesky(j)?;
        self.z(q, t, &mut w.z);
        let y = chol.solve(&(twist - j_mul(j, &w.z)));
        jt_mul(j, &y, v);
        for (vi, zi) in v.iter_mut().zip(&w.z) {
            *vi += zi;
        }
        jacobian_time_variation_lwa(self.chain, data, self.frame, v, &mut w.scratch, &mut w.jdot);
        // ż = k₀ (ẇ (q_rest − q) − w v)
        let (wt, wdot) = self.path.null_space_weight(t);
        let k = self.opts.null_space_gain;
        jt_mul(&w.jdot, &y, &mut w.c);
        for (((ci, x), r), vi) in w.c.iter_mut().zip(q).zip(self.q_rest).zip(v.iter()) {
            *ci += k * (wdot * (r - x) - wt * vi);
        }
        let r = accel - j_mul(&w.jdot, v) - j_mul(j, &w.c);
        a.copy_from_slice(&w.c);
        add_pinv_times(j, &chol, &r, a);
        Some(chol)
    }

    /// Newton corrections `q += J⁺ e` (minimum norm, no null-space motion) towards
    /// `pose`. Returns the error norms and whether the placements in `data` are
    /// at the final `q` (no correction after the last kinematics pass).
    fn correct(&self, data: &mut Data, q: &mut [f64], pose: &Pose) -> ((f64, f64), bool) {
        let mut best = (f64::INFINITY, f64::INFINITY);
        let mut fk_current = false;
        for _ in 0..20 {
            update_placements(self.chain, data, q);
            fk_current = true;
            let e = pose_error(&placement_after_fk(self.chain, data, self.frame), pose);
            best = error_norms(&e);
            if best.0 <= TARGET && best.1 <= TARGET {
                break;
            }
            jacobian_after_fk(self.chain, data, self.frame, ReferenceFrame::LocalWorldAligned);
            let Some(chol) = jjt_cholesky(&data.jacobian) else { break };
            add_pinv_times(&data.jacobian, &chol, &e, q);
            fk_current = false;
        }
        (best, fk_current)
    }
}

/// One path solve: which frame follows which path through which times, from
/// where, and the posture the null-space motion pulls towards.
#[derive(Clone, Copy, Debug)]
pub struct PathProblem<'a, T: PathTarget> {
    /// The frame that follows the path (an index from [`Chain::frame_id`]).
    pub frame: usize,
    /// The desired motion of that frame.
    pub path: &'a T,
    /// Waypoint times (s), increasing.
    pub times: &'a [f64],
    /// The posture at `times[0]`, which must already be on the path.
    pub q0: &'a [f64],
    /// The posture the null-space term pulls towards (`q_rest`).
    pub q_rest: &'a [f64],
}

/// Follow `problem.path` from `problem.q0` through the waypoint times,
/// returning q, v, a at each one.
pub fn follow_path<T: PathTarget>(
    chain: &Chain,
    data: &mut Data,
    problem: &PathProblem<T>,
    opts: FlowOptions,
) -> Result<JointTrajectory, PathFailure> {
    let PathProblem { frame, path, times, q0, q_rest } = *problem;
    let flow = Flow { chain, frame, path, q_rest, opts };
    let n = q0.len();
    let mut out = JointTrajectory::with_capacity(n, times.len());
    let mut w = Work {
        jdot: Matrix6xX::zeros(n),
        scratch: vec![(Vector3::zeros(), Vector3::zeros()); n],
        z: vec![0.0; n],
        c: vec![0.0; n],
    };
    let mut q = q0.to_vec();
    let mut k_rk = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut qs = vec![0.0; n];
    let (mut v, mut a) = (vec![0.0; n], vec![0.0; n]);
    let fail = |k: usize, r: (f64, f64), why: &str| {
        Err(PathFailure {
            waypoint: k,
            position_error: r.0,
            orientation_error: r.1,
            reason: why.to_string(),
            interrupted: false,
        })
    };
    // The first RK4 stage of an interval is the rate at the previous waypoint,
    // where the placements, J and JJᵀ's factor were just computed: it is taken there.
    let mut k1_ready = false;
    // The last path evaluation: stages at one time share it (stages 2 and 3 of a
    // substep, a substep's last and the next one's first, the interval's last and
    // the waypoint's own target).
    let mut last: Option<(f64, PathPoint)> = None;
    let mut target_at = |time: f64| match last {
        Some((t_prev, p)) if t_prev == time => p,
        _ => {
            let p = flow.path.target(time);
            last = Some((time, p));
            p
        }
    };
    for (k, &t) in times.iter().enumerate() {
        if opts.stop.is_some_and(|stop| stop()) {
            return Err(PathFailure {
                waypoint: k,
                position_error: f64::NAN,
                orientation_error: f64::NAN,
                reason: "interrupted".into(),
                interrupted: true,
            });
        }
        if k > 0 {
            let t0 = times[k - 1];
            match opts.integrator {
                Integrator::Rk4 => {
                    let h = (t - t0) / opts.substeps as f64;
                    for sub in 0..opts.substeps {
                        let ts = t0 + h * sub as f64;
                        for (stage, (dt, from)) in
                            [(0.0, 0.0), (h / 2.0, h / 2.0), (h / 2.0, h / 2.0), (h, h)].into_iter().enumerate()
                        {
                            if stage == 0 && sub == 0 && k1_ready {
                                continue;
                            }
                            let (done, rest) = k_rk.split_at_mut(stage);
                            for (i, s) in qs.iter_mut().enumerate() {
                                *s = q[i] + if stage == 0 { 0.0 } else { from * done[stage - 1][i] };
                            }
                            let time = ts + dt;
                            let point = target_at(time);
                            if flow.rate(data, At { q: &qs, t: time, target: &point }, &mut rest[0]).is_none() {
                                return fail(k, (f64::NAN, f64::NAN), "singular Jacobian");
                            }
                        }
                        for i in 0..n {
                            q[i] += h * (k_rk[0][i] + 2.0 * k_rk[1][i] + 2.0 * k_rk[2][i] + k_rk[3][i]) / 6.0;
                        }
                    }
                }
                Integrator::Taylor => {
                    let h = t - t0;
                    let (v, a) = (out.v(k - 1), out.a(k - 1));
                    let jerk = (k >= 2).then(|| (out.a(k - 2), t0 - times[k - 2]));
                    for i in 0..n {
                        let j3 = jerk.map_or(0.0, |(ap, hp)| (a[i] - ap[i]) / hp);
                        q[i] += h * (v[i] + h * (a[i] / 2.0 + h * j3 / 6.0));
                    }
                }
            }
        }
        let point = target_at(t);
        let (r, fk_current) = flow.correct(data, &mut q, &point.pose);
        if !(r.0 <= TOL_POSITION && r.1 <= TOL_ORIENTATION) || q.iter().any(|x| !x.is_finite()) {
            return fail(k, r, "did not converge");
        }
        let at = At { q: &q, t, target: &point };
        let Some(chol) = flow.velocity_acceleration(data, &mut w, at, fk_current, &mut v, &mut a) else {
            return fail(k, r, "singular Jacobian");
        };
        k1_ready = opts.integrator == Integrator::Rk4 && k + 1 < times.len();
        if k1_ready {
            flow.rate_after(data, &chol, at, &mut k_rk[0]);
        }
        out.q.extend_from_slice(&q);
        out.v.extend_from_slice(&v);
        out.a.extend_from_slice(&a);
        out.residual.push(r);
    }
    Ok(out)
}
