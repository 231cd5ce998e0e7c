//! The grip objective: the smallest squeeze force with which two finger pads
//! transmit, by friction, the wrench the held object needs along its path.
//!
//! **The wrench.** Gravity and the motion ask the gripper to apply to the object
//! `f = m (a − g)` and, about its CoM, `n_c = I α + ω × I ω` (base axes, `a` the
//! CoM's acceleration, `I` the inertia in base axes). About a point `c` the
//! moment is `n = n_c + (p_com − c) × f`.
//!
//! **The contact model** (two soft fingers). The pads face each other along the
//! grasp frame's y (the closing axis), their contact patches centred at
//! `c ± (w/2) y`, `w` the object's width between them. Each pad `i` presses with
//! a normal force `n_i`, and transmits a tangential force `t_i` (in the patch
//! plane, x and z) and a torsional moment `τ_i` about the pad normal, bounded by
//! the ellipsoidal limit surface
//! `(|t_i| / (μ n_i))² + (τ_i / (μ r n_i))² ≤ 1`,
//! with `r` the limit surface's torsion radius. Expressed in the grasp frame's
//! axes at the patches' midpoint `c`, the wrench `[f; n]` splits as
//! - normal: `n_L = F − f_y/2`, `n_R = F + f_y/2` (the squeeze `F` on both pads,
//!   the load along y shared);
//! - tangential: `t_L = (f_x/2 − n_z/w, f_z/2 + n_x/w)`,
//!   `t_R = (f_x/2 + n_z/w, f_z/2 − n_x/w)` (the moments about x and z become
//!   opposite tangential forces on the two pads);
//! - torsion: `τ_L = τ_R = n_y/2`.
//!
//! The required squeeze is then
//! `F = max(√(|t_L|² + (τ_L/r)²)/μ + f_y/2, √(|t_R|² + (τ_R/r)²)/μ − f_y/2, 0)`.
//!
//! **Which contact.** `r` describes the simulator's contact, not a continuous
//! patch: rapier resolves a box pad on a box face at the four corners of the
//! contact rectangle `a × b`, with a Coulomb cone at each, so its torsion limit is
//! `μ Σ λ_i ρ_i` with every `ρ_i` the half-diagonal: `r = ½ √(a² + b²)`. A
//! uniform-pressure patch of the same rectangle would hold less torsion (its mean
//! distance from the centre, about 0.54 of the half-diagonal for a square);
//! [`uniform_patch_radius`] gives it for comparison. On a curved object the
//! contact is what the geometry gives (`Setup::pad_patch`): a cylinder touches
//! a flat pad along a line, which rapier resolves at its two ends (`r` half its
//! length), a sphere at a point (`r` near 0: the pads hold no torsion), a mesh
//! at the facet or edge that faces the pad.

use nalgebra::{Matrix3, Vector3};

use crate::spatial::Pose;

/// The contact: friction, torsion radius and the pads' separation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PadContact {
    /// Friction coefficient μ between pad and object.
    pub friction: f64,
    /// Torsion radius r of the limit surface (m).
    pub torsion_radius: f64,
    /// Object width between the pads w (m).
    pub width: f64,
    /// The patches' midpoint in the grasp frame (m).
    pub centre: Vector3<f64>,
}

/// The object's motion at one instant, base axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectMotion {
    /// CoM acceleration (m/s²).
    pub acceleration: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Angular acceleration (rad/s²).
    pub angular_acceleration: Vector3<f64>,
}

/// The wrench the grasp must apply to the object, `[f; n]` at the patches'
/// midpoint, in the grasp frame's axes (N, N·m).
#[must_use]
pub fn required_wrench(
    mass: f64,
    inertia_com_base: &Matrix3<f64>,
    gravity: &Vector3<f64>,
    motion: &ObjectMotion,
    base_from_com: &Pose,
    base_from_grasp: &Pose,
    centre_in_grasp: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let f = (motion.acceleration - gravity) * mass;
    let w = motion.angular_velocity;
    let n_com = inertia_com_base * motion.angular_acceleration + w.cross(&(inertia_com_base * w));
    let c = base_from_grasp * nalgebra::Point3::from(*centre_in_grasp);
    let n = n_com + (base_from_com.translation.vector - c.coords).cross(&f);
    let r = base_from_grasp.rotation.inverse();
    (r * f, r * n)
}

/// The smallest squeeze force (N, on each pad) with which the two pads transmit
/// the wrench `[f; n]` (grasp axes, at the patches' midpoint); see the module docs.
#[must_use]
pub fn required_squeeze(contact: &PadContact, f: &Vector3<f64>, n: &Vector3<f64>) -> f64 {
    let (mu, r, w) = (contact.friction, contact.torsion_radius, contact.width);
    let t_l = (f.x / 2.0 - n.z / w, f.z / 2.0 + n.x / w);
    let t_r = (f.x / 2.0 + n.z / w, f.z / 2.0 - n.x / w);
    let tau = n.y / 2.0;
    let load = |t: (f64, f64)| (t.0 * t.0 + t.1 * t.1 + (tau / r) * (tau / r)).sqrt() / mu;
    (load(t_l) + f.y / 2.0).max(load(t_r) - f.y / 2.0).max(0.0)
}

/// The torsion radius of rapier's four-corner contact on an `a x b` rectangle: its half-diagonal.
#[must_use]
pub fn corner_radius(a: f64, b: f64) -> f64 {
    0.5 * (a * a + b * b).sqrt()
}

/// The torsion radius of a uniform-pressure `a x b` rectangle: the mean distance
/// of its points from its centre (for comparison with [`corner_radius`]).
#[must_use]
pub fn uniform_patch_radius(a: f64, b: f64) -> f64 {
    // Mean of √(x² + y²) over the rectangle, by the midpoint rule on a 200 x 200 grid
    // (the closed form is long; this is accurate to 1e-5 relative).
    let n = 200;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let x = (i as f64 + 0.5) / n as f64 * a - a / 2.0;
            let y = (j as f64 + 0.5) / n as f64 * b - b / 2.0;
            sum += (x * x + y * y).sqrt();
        }
    }
    sum / (n * n) as f64
}

/// Everything the grip objective needs about one grasp: the contact, the
/// object's inertia, where the grasp frame sits on it, gravity and the squeeze
/// force available.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GripProblem {
    /// The pads' contact at this grasp.
    pub contact: PadContact,
    /// Object mass (kg).
    pub mass: f64,
    /// Object inertia about its CoM, object axes (kg·m²).
    pub inertia_com: Matrix3<f64>,
    /// The grasp frame in the object frame.
    pub object_from_grasp: Pose,
    /// Gravity, base frame (m/s²).
    pub gravity: Vector3<f64>,
    /// The squeeze force of each finger the gripper has (N).
    pub available: f64,
}

impl GripProblem {
    /// The squeeze force the grasp needs with the object at `base_from_object`
    /// moving as `motion` (N).
    #[must_use]
    pub fn required(&self, base_from_object: &Pose, motion: &ObjectMotion) -> f64 {
        let r = &base_from_object.rotation;
        let inertia_base = r.matrix() * self.inertia_com * r.matrix().transpose();
        let base_from_grasp = base_from_object * self.object_from_grasp;
        let (f, n) = required_wrench(
            self.mass,
            &inertia_base,
            &self.gravity,
            motion,
            base_from_object,
            &base_from_grasp,
            &self.contact.centre,
        );
        required_squeeze(&self.contact, &f, &n)
    }
}
