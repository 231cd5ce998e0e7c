//! A user's table of joint states (`postgrasp dynamics --input`): read and
//! validated against a chain's joints ([`StateTable::read`]), then the analytic
//! core at every row ([`dynamics_table`]).
//!
//! Input: a CSV header with `q_<joint>`, `v_<joint>`, `a_<joint>` for every
//! joint of the chain (rad, rad/s, rad/s²; m for prismatic joints) and
//! optionally a direction `ux,uy,uz,wx,wy,wz` (`[v; ω]` at the frame, base
//! axes). Other columns are passed through. Errors name the file, row and column.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::Vector6;

use crate::dynamics::{crba, gravity_torques, op_space_inertia_inverse, rnea};
use crate::error::BadInput;
use crate::kinematics::{frame_jacobian, frame_placement, ReferenceFrame};
use crate::metrics::{effective_mass, tov_a2};
use crate::model::{quaternion_w_positive, Chain, Data};

/// Names of the direction columns.
pub const DIRECTION: [&str; 6] = ["ux", "uy", "uz", "wx", "wy", "wz"];

/// A validated table of joint states.
#[derive(Clone, Debug)]
pub struct StateTable {
    /// The input header, as read.
    pub header: Vec<String>,
    /// Every row's cells, as read (passed through to the output).
    pub records: Vec<Vec<String>>,
    /// Per row: q, v, a (n each) in the chain's joint order.
    pub states: Vec<[Vec<f64>; 3]>,
    /// Per row: the direction, when the table has one (non-zero).
    pub directions: Option<Vec<Vector6<f64>>>,
}

fn cell(path: &Path, header: &[String], record: &csv::StringRecord, row: usize, i: usize) -> Result<f64, BadInput> {
    let s = record.get(i).unwrap_or("");
    s.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
        BadInput(format!("{}: row {row}, column '{}': '{s}' is not a finite number", path.display(), header[i]))
    })
}

/// A joint-state CSV read in chunks: the header validated once by
/// [`StateReader::open`], the rows parsed by [`StateReader::next_chunk`], so a
/// long table streams through `dynamics` in bounded memory.
pub struct StateReader {
    path: std::path::PathBuf,
    reader: csv::Reader<std::fs::File>,
    header: Vec<String>,
    state_cols: Vec<usize>,
    u_cols: Option<Vec<usize>>,
    n: usize,
    row: usize,
}

impl StateReader {
    /// Open `path` and check its header for the joints `joints` (named in
    /// messages as those of `robot`).
    pub fn open(path: &Path, joints: &[&str], robot: &str) -> Result<StateReader, BadInput> {
        let file = path.display();
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| BadInput(format!("{file}: cannot read: {e}")))?;
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| BadInput(format!("{file}: bad header: {e}")))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut col: HashMap<&str, usize> = HashMap::new();
        for (i, h) in header.iter().enumerate() {
            if col.insert(h.as_str(), i).is_some() {
                return Err(BadInput(format!("{file}: column '{h}' appears twice")));
            }
        }
        // A q_/v_/a_ column that names no joint of the arm is a typo, not a pass-through column.
        let known: std::collections::HashSet<&str> = joints.iter().copied().collect();
        for h in &header {
            for prefix in ["q_", "v_", "a_"] {
                if let Some(j) = h.strip_prefix(prefix) {
                    if !known.contains(j) {
                        return Err(BadInput(format!(
                            "{file}: column '{h}' names no joint of the {robot} (joints: {})",
                            joints.join(", ")
                        )));
                    }
                }
            }
        }
        let mut state_cols = Vec::with_capacity(3 * joints.len());
        for prefix in ["q_", "v_", "a_"] {
            for j in joints {
                let name = format!("{prefix}{j}");
                let idx =
                    *col.get(name.as_str()).ok_or_else(|| BadInput(format!("{file}: missing column '{name}'")))?;
                state_cols.push(idx);
            }
        }
        let present: Vec<bool> = DIRECTION.iter().map(|c| col.contains_key(c)).collect();
        let has_u = present.iter().all(|&p| p);
        if !has_u && present.iter().any(|&p| p) {
            let missing: Vec<&str> = DIRECTION.iter().zip(&present).filter(|(_, &p)| !p).map(|(c, _)| *c).collect();
            return Err(BadInput(format!(
                "{file}: a direction needs all of ux,uy,uz,wx,wy,wz; missing {}",
                missing.join(",")
            )));
        }
        let u_cols = has_u.then(|| DIRECTION.iter().map(|c| col[c]).collect());
        Ok(StateReader { path: path.to_path_buf(), reader, header, state_cols, u_cols, n: joints.len(), row: 1 })
    }

    /// The header as read.
    #[must_use]
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// Whether the table has a direction (`ux..wz`).
    #[must_use]
    pub fn has_direction(&self) -> bool {
        self.u_cols.is_some()
    }

    /// The next at most `max_rows` rows (none at the end of the file).
    pub fn next_chunk(&mut self, max_rows: usize) -> Result<StateTable, BadInput> {
        let (path, n) = (self.path.as_path(), self.n);
        let file = path.display();
        let mut table = StateTable {
            header: self.header.clone(),
            records: Vec::new(),
            states: Vec::new(),
            directions: self.u_cols.as_ref().map(|_| Vec::new()),
        };
        let mut record = csv::StringRecord::new();
        while table.states.len() < max_rows {
            let more = self
                .reader
                .read_record(&mut record)
                .map_err(|e| BadInput(format!("{file}: row {}: {e}", self.row + 1)))?;
            if !more {
                break;
            }
            self.row += 1;
            let row = self.row; // 1-based, the header is row 1
            let vals: Vec<f64> =
                self.state_cols.iter().map(|&i| cell(path, &self.header, &record, row, i)).collect::<Result<_, _>>()?;
            table.states.push([vals[..n].to_vec(), vals[n..2 * n].to_vec(), vals[2 * n..].to_vec()]);
            if let (Some(dirs), Some(u_cols)) = (table.directions.as_mut(), &self.u_cols) {
                let u: Vec<f64> =
                    u_cols.iter().map(|&i| cell(path, &self.header, &record, row, i)).collect::<Result<_, _>>()?;
                let u = Vector6::from_column_slice(&u);
                if u.norm() == 0.0 {
                    return Err(BadInput(format!("{file}: row {row}: direction (ux..wz) is zero")));
                }
                dirs.push(u);
            }
            table.records.push(record.iter().map(str::to_string).collect());
        }
        Ok(table)
    }
}

/// The data rows of a CSV file, counted without keeping them (for the size
/// check before any work). A malformed row is left to the reader's own error.
pub fn count_rows(path: &Path) -> Result<u64, BadInput> {
    let mut reader = csv::ReaderBuilder::new()
        .from_path(path)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    let mut record = csv::ByteRecord::new();
    let mut rows = 0u64;
    while reader.read_byte_record(&mut record).unwrap_or(false) {
        rows += 1;
    }
    Ok(rows)
}

impl StateTable {
    /// Read all of `path` for the joints `joints` (named in messages as those of `robot`).
    pub fn read(path: &Path, joints: &[&str], robot: &str) -> Result<StateTable, BadInput> {
        StateReader::open(path, joints, robot)?.next_chunk(usize::MAX)
    }
}

/// The computed columns of [`dynamics_table`] for `joints`, with or without a direction.
#[must_use]
pub fn dynamics_columns(joints: &[&str], direction: bool) -> Vec<String> {
    let n = joints.len();
    let mut header = Vec::new();
    for prefix in ["tau_", "g_"] {
        header.extend(joints.iter().map(|j| format!("{prefix}{j}")));
    }
    header.extend(["x", "y", "z", "qx", "qy", "qz", "qw"].map(String::from));
    header.extend((0..n).flat_map(|r| (0..n).map(move |c| format!("M_{r}_{c}"))));
    header.extend((0..6).flat_map(|r| (0..n).map(move |c| format!("J_{r}_{c}"))));
    if direction {
        header.extend(["tov_a2", "effort", "effective_mass"].map(String::from));
    }
    header
}

/// How many computed columns [`dynamics_columns`] has, without building them.
#[must_use]
pub fn dynamics_column_count(n: usize, direction: bool) -> u64 {
    let n = n as u64;
    2 * n + 7 + n * n + 6 * n + if direction { 3 } else { 0 }
}

/// The analytic core at every row: the computed columns' names and, per row,
/// their values: `tau_<joint>`, `g_<joint>`, the frame pose `x,y,z,qx,qy,qz,qw`
/// (base frame, `qw >= 0`), `M_<r>_<c>`, `J_<r>_<c>` (LOCAL_WORLD_ALIGNED) and,
/// with a direction, `tov_a2`, `effort` and `effective_mass`.
#[must_use]
pub fn dynamics_table(chain: &Chain, frame: usize, table: &StateTable) -> (Vec<String>, Vec<Vec<f64>>) {
    let joints = chain.joint_names();
    let n = joints.len();
    let header = dynamics_columns(&joints, table.directions.is_some());
    let mut data = Data::new(chain);
    let mut rows = Vec::with_capacity(table.states.len());
    for (k, [q, v, a]) in table.states.iter().enumerate() {
        let tau = rnea(chain, &mut data, q, v, a).clone();
        let g = gravity_torques(chain, &mut data, q).clone();
        let pose = frame_placement(chain, &mut data, q, frame);
        let m = crba(chain, &mut data, q).clone();
        let jac = frame_jacobian(chain, &mut data, q, frame, ReferenceFrame::LocalWorldAligned).clone();
        let mut out: Vec<f64> = tau.iter().chain(g.iter()).copied().collect();
        let t = pose.translation.vector;
        let quat = quaternion_w_positive(&pose);
        out.extend([t.x, t.y, t.z, quat.i, quat.j, quat.k, quat.w]);
        out.extend((0..n).flat_map(|r| (0..n).map(move |c| (r, c))).map(|(r, c)| m[(r, c)]));
        out.extend((0..6).flat_map(|r| (0..n).map(move |c| (r, c))).map(|(r, c)| jac[(r, c)]));
        if let Some(dirs) = &table.directions {
            let u = &dirs[k];
            let li = op_space_inertia_inverse(chain, &mut data, q, frame);
            out.extend([tov_a2(&jac, u), tau.dot(&tau), effective_mass(&li, u)]);
        }
        rows.push(out);
    }
    (header, rows)
}
