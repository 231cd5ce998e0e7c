//! `postgrasp dynamics`: per-row inverse dynamics, mass matrix, Jacobian and
//! metrics for a user's CSV of joint states ([`crate::pipeline::states`]).

use std::path::PathBuf;

use nalgebra::{Translation3, Vector3};

use crate::error::{BadInput, Failure, Interrupted, StudyResult};
use crate::export::fmt_f64;
use crate::model::{gravity_if, Chain, ChainOptions, Payload, RobotTree};
use crate::output::{check_output_path, write_atomic};
use crate::pipeline::interrupt;
use crate::pipeline::states::{count_rows, dynamics_column_count, dynamics_columns, dynamics_table, StateReader};
use crate::planning::Limits;
use crate::spatial::{rotation_from_rpy, Pose};

/// A payload given on the command line: a uniform box.
#[derive(Clone, Debug)]
pub struct PayloadBox {
    /// Mass (kg).
    pub mass: f64,
    /// Edge lengths (m).
    pub size: [f64; 3],
    /// Centre in the frame (m).
    pub xyz: [f64; 3],
    /// Orientation in the frame, roll-pitch-yaw (rad).
    pub rpy: [f64; 3],
}

/// One of Baxter's two arms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaxterArm {
    /// `base -> left_gripper`.
    Left,
    /// `base -> right_gripper`.
    Right,
}

/// Which chain of the URDF.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ChainSpec {
    /// Baxter's arm: `base -> left_gripper` or `base -> right_gripper`.
    Baxter(BaxterArm),
    /// `base` (default: the URDF's root link) to `tip`.
    BaseTip {
        /// The base link.
        base: Option<String>,
        /// The tip frame.
        tip: String,
    },
}

/// What `dynamics` computes and where it writes.
#[derive(Clone, Debug)]
pub struct DynamicsOptions {
    /// Robot description.
    pub urdf: PathBuf,
    /// The chain.
    pub chain: ChainSpec,
    /// Frame of the pose, Jacobian, metrics and payload (default: the tool frame).
    pub frame: Option<String>,
    /// A tool frame (`crate::pipeline::setup::TOOL_OFFSET_FRAME`) fixed beyond the tip:
    /// x, y, z (m), roll, pitch, yaw (rad).
    pub tool_offset: Option<[f64; 6]>,
    /// Gravity on.
    pub gravity: bool,
    /// Joint damping in the torques.
    pub damping: bool,
    /// Payload box on the frame.
    pub payload: Option<PayloadBox>,
    /// Input CSV of joint states.
    pub input: PathBuf,
    /// Output CSV.
    pub output: PathBuf,
    /// Bounds on the input file and the output's cells (`--allow-large` lifts them).
    pub limits: Limits,
}

/// Refuse an output path whose directory does not exist, before any work is done.
pub fn check_output_dir(path: &std::path::Path) -> Result<(), BadInput> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !dir.is_dir() {
        return Err(BadInput(format!("cannot write {}: directory {} does not exist", path.display(), dir.display())));
    }
    check_output_path(path)
}

/// Cells (output rows x columns) computed and written between two checks for an interrupt.
const CELLS_PER_CHUNK: u64 = 1 << 18;

/// Run `dynamics`; returns the number of rows written.
pub fn write_dynamics(opts: &DynamicsOptions) -> StudyResult<usize> {
    check_output_dir(&opts.output)?;
    crate::input::check_input_file(&opts.input, opts.limits.state_file_bytes, opts.limits.allow_large)?;
    let tree = RobotTree::from_file(&opts.urdf)?;
    let (base, tip) = match &opts.chain {
        ChainSpec::Baxter(arm) => {
            ("base".to_string(), if *arm == BaxterArm::Left { "left_gripper" } else { "right_gripper" }.to_string())
        }
        ChainSpec::BaseTip { base, tip } => {
            (base.clone().unwrap_or_else(|| tree.links[tree.root].name.clone()), tip.clone())
        }
    };
    let tcp = crate::pipeline::setup::TOOL_OFFSET_FRAME;
    let default_frame = if opts.tool_offset.is_some() { tcp.to_string() } else { tip.clone() };
    let frame_name = opts.frame.clone().unwrap_or(default_frame);
    let mut chain = Chain::new(&tree, &base, &tip, &ChainOptions::default())?
        .with_gravity(gravity_if(opts.gravity))
        .with_joint_damping(opts.damping);
    chain.print_warnings();
    if let Some(o) = opts.tool_offset {
        let offset = crate::spatial::pose_from_xyz_rpy([o[0], o[1], o[2]], [o[3], o[4], o[5]]);
        chain = chain.with_frame(tcp, &tip, offset).map_err(|_| {
            BadInput(format!(
                "--tool-offset: {} has a link named '{tcp}' already: give it as --frame",
                opts.urdf.display()
            ))
        })?;
    }
    chain.frame_id(&frame_name)?;
    if let Some(p) = &opts.payload {
        let frame_from_com = Pose::from_parts(Translation3::from(Vector3::from(p.xyz)), rotation_from_rpy(p.rpy));
        chain =
            chain.with_payload(&Payload::uniform_box(&frame_name, frame_from_com, p.mass, Vector3::from(p.size)))?;
    }
    let frame = chain.frame_id(&frame_name)?;
    let joints = chain.joint_names();
    let mut reader = StateReader::open(&opts.input, &joints, &format!("chain {base} -> {tip}"))?;
    // The output's size, from the header and a row count, before any row is computed.
    let rows = count_rows(&opts.input)?;
    let columns = reader.header().len() as u64 + dynamics_column_count(joints.len(), reader.has_direction());
    opts.limits.check_input(
        &format!("{} ({rows} rows x {columns} columns, {} joints)", opts.input.display(), joints.len()),
        "output cells",
        rows as f64 * columns as f64,
        opts.limits.dynamics_cells,
    )?;
    let chunk = usize::try_from((CELLS_PER_CHUNK / columns.max(1)).clamp(1, 4096)).unwrap_or(1);
    let mut header: Vec<String> = reader.header().to_vec();
    header.extend(dynamics_columns(&joints, reader.has_direction()));
    // The rows stream through in chunks; a bad row or an interrupt stops the
    // write, and the temp file is removed (nothing is left under the output's name).
    let mut stopped: Option<Failure> = None;
    let mut written = 0usize;
    let result = write_atomic(&opts.output, |w| {
        let mut wr = ::csv::Writer::from_writer(w);
        wr.write_record(&header)?;
        loop {
            if interrupt::requested() {
                stopped =
                    Some(Interrupted(format!("dynamics interrupted after {written} rows: nothing written")).into());
                return Err(std::io::Error::other("interrupted"));
            }
            let table = match reader.next_chunk(chunk) {
                Ok(t) => t,
                Err(e) => {
                    stopped = Some(e.into());
                    return Err(std::io::Error::other("bad input"));
                }
            };
            if table.states.is_empty() {
                break;
            }
            let (_, values) = dynamics_table(&chain, frame, &table);
            if let Some(k) = values.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
                stopped = Some(
                    BadInput(format!(
                        "{}: row {}: the dynamics are not finite (a state too large to compute with)",
                        opts.input.display(),
                        written + k + 2
                    ))
                    .into(),
                );
                return Err(std::io::Error::other("bad input"));
            }
            for (record, v) in table.records.iter().zip(&values) {
                wr.write_record(record.iter().cloned().chain(v.iter().map(|x| fmt_f64(*x))))?;
            }
            written += values.len();
        }
        wr.flush()
    });
    if let Some(e) = stopped {
        return Err(e);
    }
    result?;
    Ok(written)
}
