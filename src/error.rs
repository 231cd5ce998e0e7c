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

/// Error writing an output file; names the file.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {error}")]
pub struct WriteError {
    /// The file's final path.
    pub path: PathBuf,
    /// What went wrong.
    pub error: std::io::Error,
}

/// Errors writing a recording; names the file.
#[derive(Debug, thiserror::Error)]
#[error("cannot write recording {path}: {message}")]
pub struct RecordError {
    /// The recording's final path.
    pub path: String,
    /// What went wrong.
    pub message: String,
}

/// Why a study ([`crate::study`]) or a command stopped: one of the library's
/// errors, kept whole, so that the binary takes its exit code from the kind
/// (2 for bad input, 130 when interrupted, 1 otherwise).
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// A file's content, or the analytic core on it.
    #[error(transparent)]
    Input(#[from] Error),
    /// What the user asked for.
    #[error(transparent)]
    Request(#[from] BadInput),
    /// An output file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// A recording could not be written.
    #[error(transparent)]
    Recording(#[from] RecordError),
    /// Ctrl-C or SIGTERM; the message says what was written.
    #[error(transparent)]
    Stopped(#[from] Interrupted),
    /// A `--check` gate failed.
    #[error(transparent)]
    Gates(#[from] GatesFailed),
    /// Something that is not the input's fault: a figure that cannot be
    /// drawn, a record that cannot be encoded.
    #[error("{0}")]
    Internal(String),
}

impl Failure {
    /// The process exit code for it: 130 when interrupted, 2 when the user's
    /// input is at fault, else 1.
    #[must_use]
    pub fn exit_code(&self) -> i32 {
        match self {
            Failure::Stopped(_) | Failure::Input(Error::Interrupted) => 130,
            Failure::Input(_) | Failure::Request(_) => 2,
            Failure::Write(_) | Failure::Recording(_) | Failure::Gates(_) | Failure::Internal(_) => 1,
        }
    }
}

/// `Result` of a study or command.
pub type StudyResult<T> = std::result::Result<T, Failure>;
