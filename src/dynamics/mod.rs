//! Rigid-body dynamics of a [`crate::model::Chain`]:
//! `M(q)·a + C(q, v)·v + g(q) (+ D·v) = τ`.

pub(crate) mod crba;
pub(crate) mod op_space;
pub(crate) mod rnea;

pub use crba::{crba, mass_matrix_cholesky};
pub use op_space::{op_space_inertia, op_space_inertia_inverse};
pub use rnea::{gravity_torques, nonlinear_effects, rnea};
