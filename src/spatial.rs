//! Spatial algebra: motion and force vectors, rigid-body inertia, and how they
//! move between frames.
//!
//! Conventions (Featherstone 2008, ordered as in Pinocchio):
//! - a spatial vector is `[linear; angular]`;
//! - a motion `Motion { linear: v, angular: ω }` in frame B is the velocity of
//!   the point at B's origin and the angular velocity, both in B's basis;
//! - a force `Force { linear: f, angular: n }` in B is a force and the moment
//!   about B's origin, in B's basis;
//! - a pose `parent_from_child: Pose` maps child coordinates to parent ones:
//!   `p_parent = R·p_child + r`.
//!
//! Poses are [`nalgebra::IsometryMatrix3`] (rotation matrix + translation):
//! applying a rotation matrix to vectors is cheaper than a quaternion, and the
//! algorithms apply far more than they compose.

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3, Vector6};

/// Rigid transform `parent_from_child` with a rotation-matrix rotation.
pub type Pose = IsometryMatrix3<f64>;

/// Skew-symmetric matrix `[x]×` with `[x]× y = x × y`.
#[must_use]
pub fn skew(x: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -x.z, x.y, x.z, 0.0, -x.x, -x.y, x.x, 0.0)
}

/// URDF's roll-pitch-yaw: `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
#[must_use]
pub fn rotation_from_rpy(rpy: [f64; 3]) -> Rotation3<f64> {
    Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2])
}

/// A pose from URDF `xyz` and `rpy`.
#[must_use]
pub fn pose_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), rotation_from_rpy(rpy))
}

/// Rotation vector `θ·axis` of `r` (the SO(3) log), accurate for small and
/// large angles: `θ = atan2(|vee(R − Rᵀ)|/2, (tr R − 1)/2)`, with the symmetric
/// part used near θ = π.
#[must_use]
pub fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) * 0.5;
    let c = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let sn = s.norm();
    let theta = sn.atan2(c);
    if theta < 1e-8 {
        return s; // sin θ ≈ θ to O(θ³)
    }
    if std::f64::consts::PI - theta > 1e-6 {
        return s * (theta / sn);
    }
    // Near π: R ≈ 2 a aᵀ − 𝟙, take the axis from the largest diagonal entry.
    let b = (r + r.transpose()) * 0.5 - Matrix3::identity() * c;
    let k = (0..3).max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)])).unwrap_or(0);
    let mut axis = b.column(k).into_owned();
    axis /= axis.norm();
    if axis.dot(&s) < 0.0 {
        axis = -axis;
    }
    axis * theta
}

/// Spatial motion vector (twist or spatial acceleration), `[linear; angular]`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    /// Velocity (or acceleration) of the point at the frame origin.
    pub linear: Vector3<f64>,
    /// Angular velocity (or acceleration).
    pub angular: Vector3<f64>,
}

/// Spatial force vector (wrench), `[force; moment about the origin]`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    /// Force.
    pub linear: Vector3<f64>,
    /// Moment about the frame origin.
    pub angular: Vector3<f64>,
}

impl Motion {
    /// No motion.
    pub const ZERO: Motion = Motion { linear: Vector3::new(0.0, 0.0, 0.0), angular: Vector3::new(0.0, 0.0, 0.0) };

    #[must_use]
    /// From its linear and angular parts.
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Motion { linear, angular }
    }

    /// Motion cross product `self × m` (Featherstone's `×`).
    #[must_use]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// Force cross product `self ×* f`.
    #[must_use]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// Pairing with a force: the power `fᵀ·v`.
    #[must_use]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }

    #[must_use]
    /// As `[linear; angular]`.
    pub fn to_vector6(&self) -> Vector6<f64> {
        Vector6::new(self.linear.x, self.linear.y, self.linear.z, self.angular.x, self.angular.y, self.angular.z)
    }
}

impl std::ops::Add for Motion {
    type Output = Motion;
    fn add(self, o: Motion) -> Motion {
        Motion { linear: self.linear + o.linear, angular: self.angular + o.angular }
    }
}

impl std::ops::Mul<f64> for Motion {
    type Output = Motion;
    fn mul(self, s: f64) -> Motion {
        Motion { linear: self.linear * s, angular: self.angular * s }
    }
}

impl std::ops::Add for Force {
    type Output = Force;
    fn add(self, o: Force) -> Force {
        Force { linear: self.linear + o.linear, angular: self.angular + o.angular }
    }
}

impl std::ops::AddAssign for Force {
    fn add_assign(&mut self, o: Force) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

/// Motion in the parent frame from motion in the child frame.
#[must_use]
pub fn motion_to_parent(parent_from_child: &Pose, m: &Motion) -> Motion {
    let r = parent_from_child.rotation.matrix();
    let angular = r * m.angular;
    Motion { linear: r * m.linear + parent_from_child.translation.vector.cross(&angular), angular }
}

/// Motion in the child frame from motion in the parent frame.
#[must_use]
pub fn motion_to_child(parent_from_child: &Pose, m: &Motion) -> Motion {
    let rt = parent_from_child.rotation.matrix().transpose();
    let p = &parent_from_child.translation.vector;
    Motion { linear: rt * (m.linear - p.cross(&m.angular)), angular: rt * m.angular }
}

/// Force in the parent frame from force in the child frame.
#[must_use]
pub fn force_to_parent(parent_from_child: &Pose, f: &Force) -> Force {
    let r = parent_from_child.rotation.matrix();
    let linear = r * f.linear;
    Force { linear, angular: r * f.angular + parent_from_child.translation.vector.cross(&linear) }
}

/// Rigid-body inertia about a frame's origin, stored in the linear form
/// `(m, h = m·c, I_o)`: mass, first moment and rotational inertia about the
/// origin (not the CoM). Sums and frame changes are then linear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// Mass (kg).
    pub mass: f64,
    /// First mass moment `m·c` (c: CoM in this frame).
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about this frame's origin, in this frame's basis.
    pub inertia_origin: Matrix3<f64>,
}

impl SpatialInertia {
    /// No mass.
    pub const ZERO: SpatialInertia = SpatialInertia {
        mass: 0.0,
        first_moment: Vector3::new(0.0, 0.0, 0.0),
        inertia_origin: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// From mass, CoM `c` and inertia about the CoM (all in this frame).
    #[must_use]
    pub fn from_com(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        let sc = skew(&com);
        SpatialInertia { mass, first_moment: com * mass, inertia_origin: inertia_com - sc * sc * mass }
    }

    /// A uniform solid box of edge lengths `size` centred at the origin.
    #[must_use]
    pub fn uniform_box(mass: f64, size: Vector3<f64>) -> Self {
        let (x2, y2, z2) = (size.x * size.x, size.y * size.y, size.z * size.z);
        let i = Matrix3::from_diagonal(&Vector3::new(y2 + z2, x2 + z2, x2 + y2)) * (mass / 12.0);
        SpatialInertia::from_com(mass, Vector3::zeros(), i)
    }

    /// CoM in this frame (zero for a massless inertia).
    #[must_use]
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.first_moment / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// Rotational inertia about the CoM.
    #[must_use]
    pub fn inertia_com(&self) -> Matrix3<f64> {
        let c = self.com();
        let sc = skew(&c);
        self.inertia_origin + sc * sc * self.mass
    }

    /// Spatial momentum `I·m` of a body moving with `m` (both in this frame).
    #[must_use]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: m.linear * self.mass - self.first_moment.cross(&m.angular),
            angular: self.inertia_origin * m.angular + self.first_moment.cross(&m.linear),
        }
    }

    /// Kinetic energy `½ mᵀ I m`.
    #[must_use]
    pub fn kinetic_energy(&self, m: &Motion) -> f64 {
        0.5 * m.dot(&self.mul_motion(m))
    }

    /// This inertia expressed in the parent frame, given `parent_from_self = (R, p)`:
    /// `m' = m`, `h' = R h + m p`,
    /// `I_o' = R I_o Rᵀ + m(|p|²𝟙 − p pᵀ) + 2(p·h_R)𝟙 − h_R pᵀ − p h_Rᵀ` with `h_R = R h`
    /// (the parallel-axis terms `−m[p]×² − [p]×[h_R]× − [h_R]×[p]×` expanded with
    /// `[a]×[b]× = b aᵀ − (a·b)𝟙`).
    #[must_use]
    pub fn to_parent(&self, parent_from_self: &Pose) -> SpatialInertia {
        let r = parent_from_self.rotation.matrix();
        let p = &parent_from_self.translation.vector;
        let h = r * self.first_moment;
        let m = self.mass;
        let diag = m * p.norm_squared() + 2.0 * p.dot(&h);
        // R I Rᵀ is symmetric: its upper triangle, then the parallel-axis terms, mirrored.
        let ri = r * self.inertia_origin;
        let mut i = Matrix3::zeros();
        for a in 0..3 {
            for b in a..3 {
                let rot = ri[(a, 0)] * r[(b, 0)] + ri[(a, 1)] * r[(b, 1)] + ri[(a, 2)] * r[(b, 2)];
                let x = rot - m * p[a] * p[b] - h[a] * p[b] - p[a] * h[b] + if a == b { diag } else { 0.0 };
                i[(a, b)] = x;
                i[(b, a)] = x;
            }
        }
        SpatialInertia { mass: m, first_moment: h + p * m, inertia_origin: i }
    }
}

impl std::ops::Add for SpatialInertia {
    type Output = SpatialInertia;
    fn add(self, o: SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            inertia_origin: self.inertia_origin + o.inertia_origin,
        }
    }
}

impl std::ops::AddAssign for SpatialInertia {
    fn add_assign(&mut self, o: SpatialInertia) {
        *self = *self + o;
    }
}
