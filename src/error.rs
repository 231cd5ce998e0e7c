//! The library's error types. Every variant names where the problem is (file and
//! line, link, joint, frame, field) and the offending value.

use std::path::PathBuf;

/// Errors from loading models and inputs, and from running the analytic core on bad input.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{path}: cannot read: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the OS said.
        error: std::io::Error,
    },

    /// A URDF is not well-formed XML.
    #[error("{path}:{line}:{column}: malformed XML: {message}")]
    Xml {
        /// The file.
        path: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
        /// The parser's message.
        message: String,
    },

    /// A URDF that urdf-rs cannot read.
    #[error("{path}: not a valid URDF: {message}")]
    Urdf {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },

    /// A `<link>` with a bad value.
    #[error("{at}: link '{link}': {reason}")]
    InvalidLink {
        /// `file:line`.
        at: String,
        /// The link's name.
        link: String,
        /// What is wrong, with the value.
        reason: String,
    },

    /// A `<joint>` with a bad value.
    #[error("{at}: joint '{joint}': {reason}")]
    InvalidJoint {
        /// `file:line`.
        at: String,
        /// The joint's name.
        joint: String,
        /// What is wrong, with the value.
        reason: String,
    },

    /// The links and joints do not form one tree.
    #[error("{path}: invalid kinematic tree: {reason}")]
    InvalidTree {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },

    /// A link or frame name that the model does not have.
    #[error("{path}: no link or frame named '{name}'")]
    UnknownFrame {
        /// The model's source.
        path: String,
        /// The name asked for.
        name: String,
    },

    /// A joint name that the model does not have.
    #[error("{path}: no joint named '{name}'")]
    UnknownJoint {
        /// The model's source.
        path: String,
        /// The name asked for.
        name: String,
    },

    /// A chain that cannot be cut from the tree.
    #[error("{path}: cannot build the chain {base} -> {tip}: {reason}")]
    InvalidChain {
        /// The model's source.
        path: String,
        /// The base link asked for.
        base: String,
        /// The tip frame asked for.
        tip: String,
        /// Why not.
        reason: String,
    },

    /// A payload with a bad value.
    #[error("payload: {reason}")]
    InvalidPayload {
        /// What is wrong, with the value.
        reason: String,
    },

    /// A TOML file that does not parse into its schema.
    #[error("{path}: {message}")]
    Toml {
        /// The file.
        path: String,
        /// The parser's message (with line and column).
        message: String,
    },

    /// Work stopped because Ctrl-C or SIGTERM asked it to
    /// ([`crate::pipeline::interrupt`]); nothing of it was returned.
    #[error("stopped by Ctrl-C or SIGTERM")]
    Interrupted,

    /// A field of a scene, task or candidate file with a bad value.
    #[error("{path}: field '{field}': {reason}")]
    InvalidField {
        /// The file.
        path: String,
        /// The field (dotted path, or row and column).
        field: String,
        /// What is wrong, with the value.
        reason: String,
    },
}

/// `Result` with the library's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// A problem with what the user asked for that is not a file's content: a
/// contradictory flag, an unknown grasp number, an unusable output directory
/// (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// A long command stopped on Ctrl-C or SIGTERM (exit code 130); the message
/// says what was finished and written.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);

/// A `--check` gate failed (exit code 1); the message counts the failures.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct GatesFailed(pub String);
