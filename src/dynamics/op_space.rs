//! Operational-space inertia (Khatib 1987): `Λ(q) = (J M⁻¹ Jᵀ)⁻¹` at a frame.

use nalgebra::{Cholesky, Matrix6};

use crate::data::Data;
use crate::dynamics::crba::crba_after_fk;
use crate::kinematics::fk::update_placements;
use crate::kinematics::jacobian::{jacobian_after_fk, ReferenceFrame};
use crate::model::Chain;

/// `Λ⁻¹ = J M⁻¹ Jᵀ` (6 x 6, symmetric positive semi-definite) at frame `frame`,
/// J in LOCAL_WORLD_ALIGNED (frame origin, base basis). Computed as `YᵀY` with
/// `Y = L⁻¹Jᵀ`, `M = LLᵀ`, so it stays symmetric and never needs `M⁻¹`.
#[must_use]
pub fn op_space_inertia_inverse(chain: &Chain, data: &mut Data, q: &[f64], frame: usize) -> Matrix6<f64> {
    update_placements(chain, data, q);
    crba_after_fk(chain, data);
    jacobian_after_fk(chain, data, frame, ReferenceFrame::LocalWorldAligned);
    lambda_inverse_after(data)
}

pub(crate) fn lambda_inverse_after(data: &Data) -> Matrix6<f64> {
    let chol = Cholesky::new(data.mass_matrix.clone())
        .expect("the mass matrix of a chain with positive masses is positive definite");
    let mut y = data.jacobian.transpose();
    chol.l_dirty().solve_lower_triangular_mut(&mut y);
    let li = y.transpose() * &y;
    Matrix6::from_fn(|r, c| li[(r, c)])
}

/// `Λ = (J M⁻¹ Jᵀ)⁻¹`, or `None` where `J` has rank below 6 (a singular
/// configuration, or a chain with fewer than 6 joints).
#[must_use]
pub fn op_space_inertia(chain: &Chain, data: &mut Data, q: &[f64], frame: usize) -> Option<Matrix6<f64>> {
    let li = op_space_inertia_inverse(chain, data, q, frame);
    Cholesky::new(li).map(|c| c.inverse())
}
