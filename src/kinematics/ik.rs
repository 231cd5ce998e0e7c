//! Inverse kinematics for a redundant arm.
//!
//! - [`solve_pose`]: damped least squares to one pose (pre-grasp, grasp),
//!   with a null-space pull towards a rest posture and joint limits clamped.
//! - [`follow_path`]: the redundancy-resolution flow along a time-parametrised
//!   path, `q̇ = J⁺(ẋ_d + K e) + N k₀ (q_rest − q)` (J⁺ = Jᵀ(JJᵀ)⁻¹, N = 𝟙 − J⁺J),
//!   integrated with RK4 between waypoints and Newton-corrected at each one.
//!   The returned `v = J⁺ẋ_d + N z` and `a = J⁺(ẍ_d − J̇v) + Ṅ(z − v) + N ż`
//!   (z = k₀ w(t) (q_rest − q), w the path's speed profile, see
//!   [`PathTarget::null_space_weight`]) are the exact first and second time
//!   derivatives of that flow, so they agree with finite differences of q.
//!
//! Errors and twists are LOCAL_WORLD_ALIGNED: `e = [p_d − p; log(R_d Rᵀ)]`.

use nalgebra::{Cholesky, DMatrix, DVector, Matrix6, Vector6};

use crate::data::Data;
use crate::kinematics::fk::{placement_after_fk, update_placements};
use crate::kinematics::jacobian::{jacobian_after_fk, ReferenceFrame};
use crate::model::Chain;
use crate::spatial::{log_so3, Pose};

/// Convergence thresholds: position (m) and orientation (rad) at every waypoint.
pub const TOL_POSITION: f64 = 1e-6;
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
    pub q: Vec<f64>,
    pub converged: bool,
    pub iterations: usize,
    /// Remaining position error (m).
    pub position_error: f64,
    /// Remaining orientation error (rad).
    pub orientation_error: f64,
}

/// `J⁺` (n x 6) and `N` (n x n) at the Jacobian in `data`; `None` if `JJᵀ` is singular.
fn pinv_and_null(data: &Data) -> Option<(nalgebra::MatrixXx6<f64>, DMatrix<f64>)> {
    let j = &data.jacobian;
    let jjt: Matrix6<f64> = j * j.transpose();
    let chol = Cholesky::new(jjt)?;
    let inv = chol.inverse();
    let pinv = j.transpose() * inv;
    let n = j.ncols();
    let null = DMatrix::identity(n, n) - &pinv * j;
    Some((pinv, null))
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
        let a: Matrix6<f64> = j * j.transpose() + Matrix6::identity() * lambda2;
        let Some(chol) = Cholesky::new(a) else { break };
        let mut dq = j.transpose() * chol.solve(&e);
        if let Some((_, null)) = pinv_and_null(data) {
            let pull = DVector::from_iterator(n, q.iter().zip(q_rest).map(|(x, r)| 0.1 * (r - x)));
            dq += null * pull * if enorm > 1e-4 { 1.0 } else { 0.0 };
        }
        let step = dq.amax();
        if step > 0.2 {
            dq *= 0.2 / step;
        }
        for (x, d) in q.iter_mut().zip(dq.iter()) {
            *x += d;
        }
        clamp_to_limits(chain, &mut q, 1e-3);
    }
    let converged = last.0 <= TOL_POSITION && last.1 <= TOL_ORIENTATION;
    IkSolution { q, converged, iterations: max_iterations, position_error: last.0, orientation_error: last.1 }
}

/// A desired grasp-frame motion: pose, twist `[ṗ; ω]` and its derivative at time t.
pub trait PathTarget {
    fn target(&self, t: f64) -> (Pose, Vector6<f64>, Vector6<f64>);

    /// Weight `w(t)` of the null-space pull and its derivative. Paths return
    /// `ṡ/ṡ_max` of their time law, so the pull (and with it v and a) vanishes
    /// where the path is at rest and joint motion joins holds continuously.
    fn null_space_weight(&self, _t: f64) -> (f64, f64) {
        (1.0, 0.0)
    }
}

/// Joint trajectory along a path.
#[derive(Clone, Debug, Default)]
pub struct JointTrajectory {
    pub q: Vec<Vec<f64>>,
    pub v: Vec<Vec<f64>>,
    pub a: Vec<Vec<f64>>,
    /// Remaining (position, orientation) error at each waypoint.
    pub residual: Vec<(f64, f64)>,
}

/// Where path following stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct PathFailure {
    /// Waypoint index that did not converge.
    pub waypoint: usize,
    pub position_error: f64,
    pub orientation_error: f64,
    pub reason: String,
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
}

impl Default for FlowOptions {
    fn default() -> Self {
        FlowOptions { null_space_gain: 1.0, error_gain: 10.0, substeps: 2 }
    }
}

struct Flow<'a, T: PathTarget> {
    chain: &'a Chain,
    frame: usize,
    path: &'a T,
    q_rest: &'a [f64],
    opts: FlowOptions,
}

impl<T: PathTarget> Flow<'_, T> {
    /// `q̇` of the flow at (q, t), with error feedback.
    fn rate(&self, data: &mut Data, q: &[f64], t: f64) -> Option<DVector<f64>> {
        update_placements(self.chain, data, q);
        let (pose, twist, _) = self.path.target(t);
        let e = pose_error(&placement_after_fk(self.chain, data, self.frame), &pose);
        jacobian_after_fk(self.chain, data, self.frame, ReferenceFrame::LocalWorldAligned);
        let (pinv, null) = pinv_and_null(data)?;
        let z = self.z(q, t);
        Some(pinv * (twist + e * self.opts.error_gain) + null * z)
    }

    /// `z = k₀ w(t) (q_rest − q)`.
    fn z(&self, q: &[f64], t: f64) -> DVector<f64> {
        let k = self.opts.null_space_gain * self.path.null_space_weight(t).0;
        DVector::from_iterator(q.len(), q.iter().zip(self.q_rest).map(|(x, r)| k * (r - x)))
    }

    /// Jacobian (LWA) and null-space projector at q.
    fn jn(
        &self,
        data: &mut Data,
        q: &[f64],
    ) -> Option<(nalgebra::Matrix6xX<f64>, nalgebra::MatrixXx6<f64>, DMatrix<f64>)> {
        update_placements(self.chain, data, q);
        jacobian_after_fk(self.chain, data, self.frame, ReferenceFrame::LocalWorldAligned);
        let (pinv, null) = pinv_and_null(data)?;
        Some((data.jacobian.clone(), pinv, null))
    }

    /// Exact `v` and `a` of the flow (no feedback) at q, t.
    fn velocity_acceleration(&self, data: &mut Data, q: &[f64], t: f64) -> Option<(DVector<f64>, DVector<f64>)> {
        let (_, twist, accel) = self.path.target(t);
        let (_, pinv, null) = self.jn(data, q)?;
        let z = self.z(q, t);
        let v = &pinv * twist + &null * &z;
        // J̇ and Ṅ by central differences along v (the directional derivative d/dt at this q).
        let eps = 1e-6 / v.amax().max(1e-6);
        let qp: Vec<f64> = q.iter().zip(v.iter()).map(|(x, d)| x + eps * d).collect();
        let qm: Vec<f64> = q.iter().zip(v.iter()).map(|(x, d)| x - eps * d).collect();
        let (jp, _, np) = self.jn(data, &qp)?;
        let (jm, _, nm) = self.jn(data, &qm)?;
        let jdot = (jp - jm) / (2.0 * eps);
        let ndot = (np - nm) / (2.0 * eps);
        // ż = k₀ (ẇ (q_rest − q) − w v)
        let (w, wdot) = self.path.null_space_weight(t);
        let rest_minus_q = DVector::from_iterator(q.len(), q.iter().zip(self.q_rest).map(|(x, r)| r - x));
        let zdot = (rest_minus_q * wdot - &v * w) * self.opts.null_space_gain;
        let a = &pinv * (accel - jdot * &v) + ndot * (&z - &v) + &null * zdot;
        Some((v, a))
    }

    /// Newton corrections `q += J⁺ e` (minimum norm, no null-space motion) towards the target at t.
    fn correct(&self, data: &mut Data, q: &mut [f64], t: f64) -> (f64, f64) {
        let (pose, _, _) = self.path.target(t);
        let mut best = (f64::INFINITY, f64::INFINITY);
        for _ in 0..20 {
            update_placements(self.chain, data, q);
            let e = pose_error(&placement_after_fk(self.chain, data, self.frame), &pose);
            best = error_norms(&e);
            if best.0 <= TARGET && best.1 <= TARGET {
                break;
            }
            jacobian_after_fk(self.chain, data, self.frame, ReferenceFrame::LocalWorldAligned);
            let Some((pinv, _)) = pinv_and_null(data) else { break };
            let dq = pinv * e;
            for (x, d) in q.iter_mut().zip(dq.iter()) {
                *x += d;
            }
        }
        best
    }
}

/// Follow `path` from `q0` (which must already be on the path at `times[0]`)
/// through the waypoint `times`, returning q, v, a at each one.
#[allow(clippy::too_many_arguments)] // distinct inputs of one solve; a struct would only rename them
pub fn follow_path<T: PathTarget>(
    chain: &Chain,
    data: &mut Data,
    frame: usize,
    path: &T,
    times: &[f64],
    q0: &[f64],
    q_rest: &[f64],
    opts: FlowOptions,
) -> Result<JointTrajectory, PathFailure> {
    let flow = Flow { chain, frame, path, q_rest, opts };
    let mut out = JointTrajectory::default();
    let mut q = q0.to_vec();
    let n = q.len();
    let fail = |k: usize, r: (f64, f64), why: &str| {
        Err(PathFailure { waypoint: k, position_error: r.0, orientation_error: r.1, reason: why.to_string() })
    };
    for (k, &t) in times.iter().enumerate() {
        if k > 0 {
            let t0 = times[k - 1];
            let h = (t - t0) / opts.substeps as f64;
            for sub in 0..opts.substeps {
                let ts = t0 + h * sub as f64;
                let add = |q: &[f64], d: &DVector<f64>, s: f64| -> Vec<f64> {
                    q.iter().zip(d.iter()).map(|(x, y)| x + s * y).collect()
                };
                let k1 = flow.rate(data, &q, ts);
                let k2 = k1.as_ref().and_then(|k1| flow.rate(data, &add(&q, k1, h / 2.0), ts + h / 2.0));
                let k3 = k2.as_ref().and_then(|k2| flow.rate(data, &add(&q, k2, h / 2.0), ts + h / 2.0));
                let k4 = k3.as_ref().and_then(|k3| flow.rate(data, &add(&q, k3, h), ts + h));
                let (Some(k1), Some(k2), Some(k3), Some(k4)) = (k1, k2, k3, k4) else {
                    return fail(k, (f64::NAN, f64::NAN), "singular Jacobian");
                };
                let d = (k1 + k2 * 2.0 + k3 * 2.0 + k4) / 6.0;
                for (x, y) in q.iter_mut().zip(d.iter()) {
                    *x += h * y;
                }
            }
        }
        let r = flow.correct(data, &mut q, t);
        if !(r.0 <= TOL_POSITION && r.1 <= TOL_ORIENTATION) || q.iter().any(|x| !x.is_finite()) {
            return fail(k, r, "did not converge");
        }
        let Some((v, a)) = flow.velocity_acceleration(data, &q, t) else {
            return fail(k, r, "singular Jacobian");
        };
        out.q.push(q.clone());
        out.v.push(v.as_slice().to_vec());
        out.a.push(a.as_slice().to_vec());
        out.residual.push(r);
        debug_assert_eq!(out.v.last().map(Vec::len), Some(n));
    }
    Ok(out)
}
