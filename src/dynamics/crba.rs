//! Composite-rigid-body algorithm for the joint-space inertia matrix
//! (Featherstone 2008, §6.2).

use nalgebra::DMatrix;

use crate::kinematics::fk::update_placements;
use crate::model::Chain;
use crate::model::Data;
use crate::spatial::motion_to_parent;

/// The joint-space mass matrix `M(q)` (n x n, symmetric positive definite).
///
/// Composite inertias in the base frame (as Pinocchio does): every body's
/// inertia and joint axis `S_i` are expressed in the base frame once, the
/// backward pass adds each body's composite inertia to its parent's (no frame
/// change), and `M_ij = M_ji = S_jᵀ (I^c_i S_i)` for i and each ancestor j.
/// Equivalent to the columns `rnea(q, 0, e_i) − rnea(q, 0, 0)` (tested).
pub fn crba<'d>(chain: &Chain, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    update_placements(chain, data, q);
    crba_after_fk(chain, data);
    &data.mass_matrix
}

pub(crate) fn crba_after_fk(chain: &Chain, data: &mut Data) {
    let n = chain.nv();
    for (i, body) in chain.bodies.iter().enumerate() {
        let x = &data.base_from_body[i];
        data.composite[i] = body.inertia.to_parent(x);
        data.axis_base[i] = motion_to_parent(x, &body.motion_subspace());
    }
    let m = data.mass_matrix.as_mut_slice();
    for i in (0..n).rev() {
        let f = data.composite[i].mul_motion(&data.axis_base[i]);
        let mut j = Some(i);
        while let Some(k) = j {
            let mij = data.axis_base[k].dot(&f);
            // Column-major: (i, k) and (k, i).
            m[i + k * n] = mij;
            m[k + i * n] = mij;
            j = chain.bodies[k].parent;
        }
        if let Some(p) = chain.bodies[i].parent {
            let c = data.composite[i];
            data.composite[p] += c;
        }
    }
}

/// Cholesky factorisation `M(q) = L Lᵀ` of the mass matrix, for solving
/// `M x = b` without forming `M⁻¹` (forward dynamics, Λ). `Some` for every valid
/// [`Chain`] (its bodies have positive-definite inertias); `None` only where the
/// numbers overflow.
#[must_use]
pub fn mass_matrix_cholesky(
    chain: &Chain,
    data: &mut Data,
    q: &[f64],
) -> Option<nalgebra::Cholesky<f64, nalgebra::Dyn>> {
    let m = crba(chain, data, q).clone();
    nalgebra::Cholesky::new(m)
}
