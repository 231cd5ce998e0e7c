//! What the robot must do: the scene (robot, table, object, grasps), tasks (the
//! object's path), time laws, and the sampled grasp-frame trajectory.

pub(crate) mod candidates;
pub mod checks;
pub mod defaults;
pub(crate) mod grasp;
pub(crate) mod gripper;
pub(crate) mod limits;
pub mod path_file;
pub(crate) mod scene;
pub mod spline;
pub(crate) mod task;
pub(crate) mod time_law;
pub(crate) mod trajectory;
pub mod variation;

pub use candidates::{
    file_safe, load_candidate_file, unit_quaternion, GraspSelection, GraspSource, GraspSpace, DEFAULT_CONE_FRICTION,
};
pub use grasp::Grasp;
pub use gripper::{GraspModel, Gripper, GripperPart, PadPatch};
pub use limits::Limits;
pub use scene::{ControllerSettings, Safety, Scene, Timing};
pub use task::{ObjectState, Phase, Segment, Task, Turn};
pub use time_law::TimeLaw;
pub use trajectory::{sample_times, GraspPath, LinePath, Waypoint};

use crate::error::Error;

/// Read a TOML file into `T`, with the file named in every error.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, source: &str) -> Result<T, Error> {
    toml::from_str(text)
        .map_err(|e| Error::Toml { path: source.to_string(), message: e.to_string().trim_end().to_string() })
}

pub(crate) fn field_err(path: &str, field: &str, reason: impl Into<String>) -> Error {
    Error::InvalidField { path: path.to_string(), field: field.to_string(), reason: reason.into() }
}

/// Check that numbers are finite; names the field and the value.
pub(crate) fn check_finite(path: &str, field: &str, values: &[f64]) -> Result<(), Error> {
    if let Some(x) = values.iter().find(|x| !x.is_finite()) {
        return Err(field_err(path, field, format!("{x} is not a finite number")));
    }
    Ok(())
}
