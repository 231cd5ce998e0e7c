//! Contact queries between boxes (parry3d) for the feasibility filter, in
//! nalgebra types: the one place outside the simulation that needs parry.

use nalgebra::Vector3;
use parry3d_f64::query::contact;
use parry3d_f64::shape::Cuboid;

use crate::engine::convert::{pose_to_glam, vec_to_glam};
use crate::spatial::Pose;

/// A box given by its half extents (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxShape {
    /// Half the edge lengths along the box's own axes.
    pub half_extents: Vector3<f64>,
}

impl BoxShape {
    /// Half extents of the axis-aligned box around this box at `pose`.
    #[must_use]
    pub fn aabb_half(&self, pose: &Pose) -> Vector3<f64> {
        pose.rotation.matrix().abs() * self.half_extents
    }
}

/// Penetration depth (> 0, m) of box `a` at `pose_a` into box `b` at `pose_b`, if they overlap.
#[must_use]
pub fn penetration(a: &BoxShape, pose_a: &Pose, b: &BoxShape, pose_b: &Pose) -> Option<f64> {
    let (ca, cb) = (Cuboid::new(vec_to_glam(&a.half_extents)), Cuboid::new(vec_to_glam(&b.half_extents)));
    match contact(&pose_to_glam(pose_a), &ca, &pose_to_glam(pose_b), &cb, 0.0) {
        Ok(Some(c)) if c.dist < 0.0 => Some(-c.dist),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_4, SQRT_2};

    use nalgebra::{Rotation3, Translation3};

    use super::*;

    fn at(x: f64, yaw: f64) -> Pose {
        Pose::from_parts(Translation3::new(x, 0.0, 0.0), Rotation3::from_euler_angles(0.0, 0.0, yaw))
    }

    /// Face to face, the depth is the overlap of the two extents along x; boxes that
    /// only touch (exact in binary) or stand apart do not penetrate: the callers
    /// take any `Some` as an overlap of that depth.
    #[test]
    fn the_depth_is_the_overlap_and_touching_is_none() {
        let a = BoxShape { half_extents: Vector3::new(0.5, 0.25, 0.25) };
        let b = BoxShape { half_extents: Vector3::new(0.25, 0.5, 0.5) };
        assert_eq!(penetration(&a, &at(0.0, 0.0), &b, &at(0.75, 0.0)), None);
        assert_eq!(penetration(&a, &at(0.0, 0.0), &b, &at(0.875, 0.0)), None);
        for depth in [1e-3, 0.0625, 0.2] {
            let d = penetration(&a, &at(0.0, 0.0), &b, &at(0.75 - depth, 0.0)).expect("overlapping boxes");
            assert!((d - depth).abs() < 1e-12, "depth {d} for an overlap of {depth}");
        }
        // A cube turned 45° about z pushes its edge into a's face: its reach along x is
        // the half-diagonal 0.25·√2, so at x = 0.5 + 0.25·√2 − 1 mm it is 1 mm deep.
        let c = BoxShape { half_extents: Vector3::new(0.25, 0.25, 0.25) };
        let x = 0.5 + 0.25 * SQRT_2 - 1e-3;
        let d = penetration(&a, &at(0.0, 0.0), &c, &at(x, FRAC_PI_4)).expect("the edge is in");
        assert!((d - 1e-3).abs() < 1e-12, "edge depth {d}");
        assert_eq!(penetration(&a, &at(0.0, 0.0), &c, &at(x + 2e-3, FRAC_PI_4)), None);
        // aabb_half of the turned cube: the half-diagonal along x and y.
        let h = c.aabb_half(&at(x, FRAC_PI_4));
        assert!((h - Vector3::new(0.25 * SQRT_2, 0.25 * SQRT_2, 0.25)).norm() < 1e-15);
    }
}
