//! Everything the paper evaluates at one waypoint, from one forward-kinematics pass.

use nalgebra::{DMatrix, DVector, Matrix6, Matrix6xX, Vector6};

use crate::dynamics::crba::crba_after_fk;
use crate::dynamics::op_space::lambda_inverse_after;
use crate::dynamics::rnea::rnea_after_fk;
use crate::kinematics::fk::{placement_after_fk, update_placements};
use crate::kinematics::jacobian::{jacobian_after_fk, ReferenceFrame};
use crate::metrics::pointwise::{effective_mass, tov_a2_with};
use crate::model::Chain;
use crate::model::Data;
use crate::spatial::Pose;

/// Per-waypoint metric bundle at the grasp frame (LOCAL_WORLD_ALIGNED).
#[derive(Clone, Debug)]
pub struct WaypointBundle {
    /// `base_from_frame`.
    pub pose: Pose,
    /// Inverse dynamics `τ = RNEA(q, v, a)` of the chain as given (payload included if attached), N·m.
    pub tau: DVector<f64>,
    /// Effort integrand `τᵀτ` (N²·m²).
    pub effort: f64,
    /// TOV integrand `a²` along `u`.
    pub tov_a2: f64,
    /// Effective mass along `u` (kg for a translation).
    pub effective_mass: f64,
    /// Frame Jacobian (LOCAL_WORLD_ALIGNED).
    pub jacobian: Matrix6xX<f64>,
    /// Joint-space mass matrix.
    pub mass_matrix: DMatrix<f64>,
    /// `Λ⁻¹ = J M⁻¹ Jᵀ`.
    pub lambda_inv: Matrix6<f64>,
}

/// The scalar outputs of one waypoint; `τ`, `J` and `M` stay in the [`Data`] they were computed in.
#[derive(Clone, Copy, Debug)]
pub struct WaypointScalars {
    /// `base_from_frame`.
    pub pose: Pose,
    /// `τᵀτ` (N²·m²).
    pub effort: f64,
    /// `a²` along `u`.
    pub tov_a2: f64,
    /// Effective mass along `u` (kg).
    pub effective_mass: f64,
    /// `Λ⁻¹ = J M⁻¹ Jᵀ`.
    pub lambda_inv: Matrix6<f64>,
}

/// [`waypoint_bundle`] without copying its matrices out: `τ` is left in
/// `data.tau`, `J` in `data.jacobian`, `M` in `data.mass_matrix`. Allocation-free
/// (except a² by SVD at a numerically singular J).
pub fn waypoint_scalars(
    chain: &Chain,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    frame: usize,
    u: &Vector6<f64>,
) -> WaypointScalars {
    update_placements(chain, data, q);
    let pose = placement_after_fk(chain, data, frame);
    jacobian_after_fk(chain, data, frame, ReferenceFrame::LocalWorldAligned);
    crba_after_fk(chain, data);
    let lambda_inv = lambda_inverse_after(data);
    rnea_after_fk(chain, data, v, a, true);
    // The pointwise metrics are for u/|u|; for u itself they scale by 1/|u|²
    // (u = 0: both are 0, as documented, not 0/0).
    let len2 = u.norm_squared();
    let scale = if len2 == 0.0 || (len2 - 1.0).abs() <= 1e-12 { 1.0 } else { len2 };
    let tov = tov_a2_with(&data.jacobian, u, &mut data.jt, &mut data.col) / scale;
    WaypointScalars {
        pose,
        effort: data.tau.dot(&data.tau),
        tov_a2: tov,
        effective_mass: effective_mass(&lambda_inv, u) / scale,
        lambda_inv,
    }
}

/// Compute `J`, `M`, `Λ⁻¹`, `a²`, `m_e` and `τ` at `(q, v, a)` for frame `frame`
/// and direction `u` (`[v; ω]`, base basis). `a² = 1/(uᵀ(JJᵀ)⁻¹u)` and
/// `m_e = 1/(uᵀΛ⁻¹u)` are for `u` as given (a path's direction is unit in
/// `√(|v|² + L²|ω|²)`, not in Euclidean length once the object turns); a `u`
/// of Euclidean length 1 to 1e-12 is taken as unit.
pub fn waypoint_bundle(
    chain: &Chain,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    frame: usize,
    u: &Vector6<f64>,
) -> WaypointBundle {
    let s = waypoint_scalars(chain, data, q, v, a, frame, u);
    WaypointBundle {
        pose: s.pose,
        effort: s.effort,
        tau: data.tau.clone(),
        tov_a2: s.tov_a2,
        effective_mass: s.effective_mass,
        jacobian: data.jacobian.clone(),
        mass_matrix: data.mass_matrix.clone(),
        lambda_inv: s.lambda_inv,
    }
}
