//! The paper's post-grasp metrics, pointwise (`pointwise`) and bundled per
//! waypoint (`bundle`); the grip objective (`grip`); the objectives, their
//! values and costs, and the paper's comparison ([`objective`]); the Pareto
//! front ([`pareto`]).

pub(crate) mod bundle;
pub(crate) mod grip;
pub mod objective;
pub mod pareto;
pub(crate) mod pointwise;
pub mod safety;
pub mod stats;

pub use bundle::{waypoint_bundle, waypoint_scalars, WaypointBundle, WaypointScalars};
pub use grip::{
    corner_radius, required_squeeze, required_wrench, uniform_patch_radius, GripProblem, ObjectMotion, PadContact,
};
pub use pointwise::{effective_mass, tov_a2, tov_a2_svd};
