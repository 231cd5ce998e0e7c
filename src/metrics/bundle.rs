//! Everything the paper evaluates at one waypoint, from one forward-kinematics pass.

use nalgebra::{DMatrix, DVector, Matrix6, Matrix6xX, Vector6};

use crate::data::Data;
use crate::dynamics::crba::crba_after_fk;
use crate::dynamics::op_space::lambda_inverse_after;
use crate::dynamics::rnea::rnea_after_fk;
use crate::kinematics::fk::{placement_after_fk, update_placements};
use crate::kinematics::jacobian::{jacobian_after_fk, ReferenceFrame};
use crate::metrics::pointwise::{effective_mass, tov_a2};
use crate::model::Chain;
use crate::spatial::Pose;

/// Per-waypoint metric bundle at the grasp frame (LOCAL_WORLD_ALIGNED).
#[derive(Clone, Debug)]
pub struct WaypointMetrics {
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
    pub jacobian: Matrix6xX<f64>,
    pub mass_matrix: DMatrix<f64>,
    pub lambda_inv: Matrix6<f64>,
}

/// Compute `J`, `M`, `Λ⁻¹`, `a²`, `m_e` and `τ` at `(q, v, a)` for frame `frame`
/// and unit direction `u` (`[v; ω]`, base basis).
pub fn waypoint_bundle(
    chain: &Chain,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    frame: usize,
    u: &Vector6<f64>,
) -> WaypointMetrics {
    update_placements(chain, data, q);
    let pose = placement_after_fk(chain, data, frame);
    jacobian_after_fk(chain, data, frame, ReferenceFrame::LocalWorldAligned);
    crba_after_fk(chain, data);
    let lambda_inv = lambda_inverse_after(data);
    rnea_after_fk(chain, data, v, a, true);
    let tau = data.tau.clone();
    WaypointMetrics {
        pose,
        effort: tau.dot(&tau),
        tau,
        tov_a2: tov_a2(&data.jacobian, u),
        effective_mass: effective_mass(&lambda_inv, u),
        jacobian: data.jacobian.clone(),
        mass_matrix: data.mass_matrix.clone(),
        lambda_inv,
    }
}
