//! Grasp candidates: the tool frame's pose in the object frame.

use nalgebra::{Translation3, Vector3};

use crate::spatial::Pose;

/// One grasp: where the tool frame must be relative to the object when it closes.
#[derive(Clone, Debug, PartialEq)]
pub struct Grasp {
    /// 1-based number, as the paper numbers its grasps.
    pub number: usize,
    /// Tool (grasp) frame in the object frame, `X_obj_grasp`.
    pub object_from_grasp: Pose,
    /// Pre-grasp tool pose in the object frame: the grasp raised along the object's z.
    pub object_from_pregrasp: Pose,
}

impl Grasp {
    #[must_use]
    pub fn new(number: usize, object_from_grasp: Pose, pregrasp_height: f64) -> Grasp {
        let object_from_pregrasp = Translation3::from(Vector3::new(0.0, 0.0, pregrasp_height)) * object_from_grasp;
        Grasp { number, object_from_grasp, object_from_pregrasp }
    }
}
