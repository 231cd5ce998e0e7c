//! postgrasp: which grasp of an object is best for the motion that follows it?
//!
//! An analytic core (URDF -> validated tree -> serial chain; forward
//! kinematics, Jacobians, RNEA, CRBA, operational-space inertia, payloads) and
//! the post-grasp metrics of Ghalamzan, Mavrakis and Stolkin (ICRoM 2017):
//! task-oriented velocity manipulability (TOV), joint torque effort (TME) and
//! effective mass (TEM); above it the pipeline of one (task, grasp) run, a
//! rapier3d simulation of it, MCAP recordings and the exporters.
//!
//! Layers, each depending only on those before it:
//! - the analytic core: [`spatial`], [`model`], [`kinematics`], [`dynamics`],
//!   [`metrics`], [`control`] (no I/O beyond reading a URDF in
//!   [`model::RobotTree::from_file`]);
//! - [`planning`]: scenes, tasks, grasps and candidate files, the paths to follow;
//! - [`engine`]: the adapter to rapier3d and parry3d;
//! - [`pipeline`]: one analytic run, the feasibility filter, the task x grasp sweep;
//! - [`sim`]: one simulated pick and place in the engine;
//! - [`record`] (MCAP) and [`export`] (CSV, JSON, Markdown, figures);
//! - [`study`]: the studies (evaluate, sweep, simulate, pareto, robust) in one
//!   shape, their shards and merge;
//! - [`commands`] (one thin function per subcommand) and [`cli`] (clap).
//!
//! See ARCHITECTURE.md for the codemap, the invariants and the conventions.

#![warn(missing_docs)]

pub mod cli;
pub mod commands;
pub mod control;
pub mod dynamics;
pub mod engine;
pub mod error;
pub mod export;
pub mod gates;
pub mod input;
pub mod kinematics;
pub mod metrics;
pub mod model;
pub mod output;
pub mod pipeline;
pub mod planning;
pub mod record;
pub mod sim;
pub mod spatial;
pub mod study;

pub use error::{Error, Result};
pub use model::Data;
