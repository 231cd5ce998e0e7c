//! The physical scene around the robot: the table the object stands on and
//! the object itself (its solid, mass properties and start pose). The scene
//! file's reader, the engine's world and the recordings all take these.

use nalgebra::{Matrix3, Vector3};

use crate::model::Solid;
use crate::spatial::Pose;

/// The table: a fixed box.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Edge lengths (m).
    pub size: Vector3<f64>,
    /// Centre of the box in the base frame (axis-aligned).
    pub position: Vector3<f64>,
}

impl Table {
    /// Height of the top surface in the base frame.
    #[must_use]
    pub fn top(&self) -> f64 {
        self.position.z + self.size.z / 2.0
    }
}

/// The object: a rigid solid of uniform density (or a given inertia).
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectSpec {
    /// Its shape in the object frame.
    pub solid: Solid,
    /// Edge lengths of its bounding box, object axes (m): a box's size.
    pub size: Vector3<f64>,
    /// The centre of mass in the object frame (m): zero for a box, a
    /// cylinder and a sphere (their frame is their centre); a mesh's own frame
    /// need not be at its CoM.
    pub com: Vector3<f64>,
    /// Mass (kg).
    pub mass: f64,
    /// Rotational inertia about the CoM, object axes.
    pub inertia_com: Matrix3<f64>,
    /// Object frame (the box's, cylinder's or sphere's centre, a mesh file's frame) in the base frame at the start.
    pub base_from_object: Pose,
}

impl ObjectSpec {
    /// Radius of gyration about the CoM, `√(tr I / 2m)` (m): the RMS distance
    /// of the mass from the CoM, the default turn length of a task's direction.
    #[must_use]
    pub fn radius_of_gyration(&self) -> f64 {
        (self.inertia_com.trace() / (2.0 * self.mass)).sqrt()
    }

    /// Height of the object's lowest point in the base frame (m).
    #[must_use]
    pub fn lowest_point(&self) -> f64 {
        self.solid.lowest_point(&self.base_from_object)
    }

    /// The centre of mass as a pose in the object frame (its axes the object's).
    #[must_use]
    pub fn object_from_com(&self) -> Pose {
        Pose::from_parts(nalgebra::Translation3::from(self.com), nalgebra::Rotation3::identity())
    }

    /// Whether it is a box (the feasibility filter, the dense set and the grip
    /// model take its faces as flat pads' partners).
    #[must_use]
    pub fn is_box(&self) -> bool {
        matches!(self.solid, Solid::Box { .. })
    }
}
