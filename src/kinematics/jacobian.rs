//! Geometric frame Jacobians, rows `[linear; angular]`, in Pinocchio's three
//! conventions.

use crate::data::Data;
use crate::kinematics::fk::{placement_after_fk, update_placements};
use crate::model::Chain;

/// Which point and basis a Jacobian's twist is expressed at (as in Pinocchio).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// Spatial twist in the base frame: velocity of the point coinciding with
    /// the base origin, base basis (`[ṗ − ω×p; ω]`).
    World,
    /// Body twist: velocity of the frame origin and angular velocity, both in
    /// the frame's own basis.
    Local,
    /// Velocity of the frame origin and angular velocity in the base basis
    /// (`[ṗ; ω]`). The one the metrics use.
    LocalWorldAligned,
}

/// The 6 x n Jacobian `J(q)` of frame `frame` such that `twist = J(q)·v` in
/// convention `rf`. Columns of joints that do not move the frame are zero.
///
/// For a revolute joint j with base-frame axis `z_j` through `p_j`, the
/// LOCAL_WORLD_ALIGNED column at frame origin `p` is `[z_j × (p − p_j); z_j]`.
pub fn frame_jacobian<'d>(
    chain: &Chain,
    data: &'d mut Data,
    q: &[f64],
    frame: usize,
    rf: ReferenceFrame,
) -> &'d nalgebra::Matrix6xX<f64> {
    update_placements(chain, data, q);
    jacobian_after_fk(chain, data, frame, rf);
    &data.jacobian
}

pub(crate) fn jacobian_after_fk(chain: &Chain, data: &mut Data, frame: usize, rf: ReferenceFrame) {
    let base_from_frame = placement_after_fk(chain, data, frame);
    let p = base_from_frame.translation.vector;
    let r = *base_from_frame.rotation.matrix();
    data.jacobian.fill(0.0);
    let mut body = chain.frames[frame].body;
    while let Some(j) = body {
        let x = &data.base_from_body[j];
        let z = x.rotation * chain.bodies[j].axis;
        let pj = x.translation.vector;
        let (lin, ang) = match rf {
            ReferenceFrame::LocalWorldAligned => (z.cross(&(p - pj)), z),
            ReferenceFrame::World => (pj.cross(&z), z),
            ReferenceFrame::Local => (r.transpose() * z.cross(&(p - pj)), r.transpose() * z),
        };
        let mut col = data.jacobian.column_mut(j);
        col.fixed_rows_mut::<3>(0).copy_from(&lin);
        col.fixed_rows_mut::<3>(3).copy_from(&ang);
        body = chain.bodies[j].parent;
    }
}
