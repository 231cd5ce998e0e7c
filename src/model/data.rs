//! [`Data`]: preallocated buffers the algorithms write into, one per chain and
//! thread, so that a hot loop does not allocate (Pinocchio's `Data`). It holds
//! no state an algorithm depends on: every public algorithm recomputes the
//! kinematics it needs from the `q` it is given.

use nalgebra::{DMatrix, DVector, Dyn, Matrix6xX, OMatrix, U6};

use crate::model::chain::Chain;
use crate::spatial::{Force, Motion, Pose, SpatialInertia};

#[derive(Clone, Debug)]
/// Buffers for one chain (see the module docs).
pub struct Data {
    /// Per body: `parent_from_body` at the last `q`.
    pub parent_from_body: Vec<Pose>,
    /// Per body: `base_from_body` at the last `q`.
    pub base_from_body: Vec<Pose>,
    /// Per body: spatial velocity, acceleration and force (body frame).
    pub(crate) v: Vec<Motion>,
    pub(crate) a: Vec<Motion>,
    pub(crate) f: Vec<Force>,
    pub(crate) composite: Vec<SpatialInertia>,
    /// Per body: its joint's motion subspace in the base frame (CRBA).
    pub(crate) axis_base: Vec<Motion>,
    /// Output of `rnea` and friends (n).
    pub tau: DVector<f64>,
    /// Output of `crba` (n x n, both triangles filled).
    pub mass_matrix: DMatrix<f64>,
    /// Output of `frame_jacobian` (6 x n).
    pub jacobian: Matrix6xX<f64>,
    /// Scratch: Jᵀ-shaped (n x 6), a column (n), and the mass-matrix factor (n x n).
    pub(crate) jt: OMatrix<f64, Dyn, U6>,
    pub(crate) col: Vec<f64>,
    pub(crate) factor: Option<DMatrix<f64>>,
}

impl Data {
    #[must_use]
    /// Buffers sized for `chain`.
    pub fn new(chain: &Chain) -> Data {
        let n = chain.nv();
        Data {
            parent_from_body: vec![Pose::identity(); n],
            base_from_body: vec![Pose::identity(); n],
            v: vec![Motion::ZERO; n],
            a: vec![Motion::ZERO; n],
            f: vec![Force::default(); n],
            composite: vec![SpatialInertia::ZERO; n],
            axis_base: vec![Motion::ZERO; n],
            tau: DVector::zeros(n),
            mass_matrix: DMatrix::zeros(n, n),
            jacobian: Matrix6xX::zeros(n),
            jt: OMatrix::<f64, Dyn, U6>::zeros(n),
            col: vec![0.0; n],
            factor: Some(DMatrix::zeros(n, n)),
        }
    }
}
