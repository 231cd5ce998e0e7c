//! `postgrasp dynamics`: per-row inverse dynamics, mass matrix, Jacobian and
//! metrics for a user's CSV of joint states.

use std::collections::HashMap;
use std::path::PathBuf;

use anyhow::{bail, Context};
use nalgebra::{Translation3, Vector3, Vector6};

use crate::data::Data;
use crate::dynamics::{crba, gravity_torques, rnea};
use crate::kinematics::{frame_jacobian, frame_placement, ReferenceFrame};
use crate::metrics::{effective_mass, tov_a2};
use crate::model::{quaternion_w_positive, Chain, ChainOptions, Payload, RobotTree};
use crate::report::{fmt_f64, write_atomic};
use crate::spatial::{rotation_from_rpy, Pose};

/// Marker for errors caused by the user's input (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// A payload given on the command line: a uniform box.
#[derive(Clone, Debug)]
pub struct PayloadBox {
    pub mass: f64,
    pub size: [f64; 3],
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

#[derive(Clone, Debug)]
pub struct DynamicsArgs {
    pub urdf: PathBuf,
    pub arm: String,
    pub frame: Option<String>,
    pub gravity: bool,
    pub damping: bool,
    pub payload: Option<PayloadBox>,
    pub input: PathBuf,
    pub output: PathBuf,
}

const DIRECTION: [&str; 6] = ["ux", "uy", "uz", "wx", "wy", "wz"];

/// Refuse an output path whose directory does not exist, before any work is done.
pub fn check_output_dir(path: &std::path::Path) -> Result<(), BadInput> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !dir.is_dir() {
        return Err(BadInput(format!("cannot write {}: directory {} does not exist", path.display(), dir.display())));
    }
    Ok(())
}

pub fn run(args: &DynamicsArgs) -> anyhow::Result<usize> {
    check_output_dir(&args.output)?;
    let tree = RobotTree::from_file(&args.urdf)?;
    let tip = format!("{}_gripper", args.arm);
    let frame_name = args.frame.clone().unwrap_or_else(|| tip.clone());
    let mut chain = Chain::new(&tree, "base", &tip, &ChainOptions::default())?
        .with_gravity(if args.gravity { crate::model::STANDARD_GRAVITY } else { Vector3::zeros() })
        .with_joint_damping(args.damping);
    chain.frame_id(&frame_name)?;
    if let Some(p) = &args.payload {
        let frame_from_com = Pose::from_parts(Translation3::from(Vector3::from(p.xyz)), rotation_from_rpy(p.rpy));
        chain =
            chain.with_payload(&Payload::uniform_box(&frame_name, frame_from_com, p.mass, Vector3::from(p.size)))?;
    }
    let frame = chain.frame_id(&frame_name)?;
    let joints: Vec<String> = chain.joint_names().iter().map(|s| s.to_string()).collect();
    let n = joints.len();

    let input = &args.input;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(input)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", input.display())))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| BadInput(format!("{}: bad header: {e}", input.display())))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut col: HashMap<&str, usize> = HashMap::new();
    for (i, h) in header.iter().enumerate() {
        if col.insert(h.as_str(), i).is_some() {
            bail!(BadInput(format!("{}: column '{h}' appears twice", input.display())));
        }
    }
    // A q_/v_/a_ column that names no joint of the arm is a typo, not a pass-through column.
    for h in &header {
        for prefix in ["q_", "v_", "a_"] {
            if let Some(j) = h.strip_prefix(prefix) {
                if !joints.iter().any(|x| x == j) {
                    bail!(BadInput(format!(
                        "{}: column '{h}' names no joint of the {} arm (joints: {})",
                        input.display(),
                        args.arm,
                        joints.join(", ")
                    )));
                }
            }
        }
    }
    let mut state_cols = Vec::with_capacity(3 * n);
    for prefix in ["q_", "v_", "a_"] {
        for j in &joints {
            let name = format!("{prefix}{j}");
            let idx = *col
                .get(name.as_str())
                .ok_or_else(|| BadInput(format!("{}: missing column '{name}'", input.display())))?;
            state_cols.push(idx);
        }
    }
    let present: Vec<bool> = DIRECTION.iter().map(|c| col.contains_key(c)).collect();
    let has_u = present.iter().all(|&p| p);
    if !has_u && present.iter().any(|&p| p) {
        let missing: Vec<&str> = DIRECTION.iter().zip(&present).filter(|(_, &p)| !p).map(|(c, _)| *c).collect();
        bail!(BadInput(format!(
            "{}: a direction needs all of ux,uy,uz,wx,wy,wz; missing {}",
            input.display(),
            missing.join(",")
        )));
    }
    let u_cols: Vec<usize> = if has_u { DIRECTION.iter().map(|c| col[c]).collect() } else { vec![] };

    let mut out_header = header.clone();
    for prefix in ["tau_", "g_"] {
        out_header.extend(joints.iter().map(|j| format!("{prefix}{j}")));
    }
    out_header.extend(["x", "y", "z", "qx", "qy", "qz", "qw"].map(String::from));
    out_header.extend((0..n).flat_map(|r| (0..n).map(move |c| format!("M_{r}_{c}"))));
    out_header.extend((0..6).flat_map(|r| (0..n).map(move |c| format!("J_{r}_{c}"))));
    if has_u {
        out_header.extend(["tov_a2", "effort", "effective_mass"].map(String::from));
    }

    let mut data = Data::new(&chain);
    let mut rows: Vec<Vec<String>> = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let row = k + 2; // 1-based, after the header line
        let record = record.map_err(|e| BadInput(format!("{}: row {row}: {e}", input.display())))?;
        let cell = |i: usize| -> Result<f64, BadInput> {
            let s = record.get(i).unwrap_or("");
            s.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                BadInput(format!(
                    "{}: row {row}, column '{}': '{s}' is not a finite number",
                    input.display(),
                    header[i]
                ))
            })
        };
        let vals: Vec<f64> = state_cols.iter().map(|&i| cell(i)).collect::<Result<_, _>>()?;
        let (q, rest) = vals.split_at(n);
        let (v, a) = rest.split_at(n);
        let tau = rnea(&chain, &mut data, q, v, a).clone();
        let g = gravity_torques(&chain, &mut data, q).clone();
        let pose = frame_placement(&chain, &mut data, q, frame);
        let m = crba(&chain, &mut data, q).clone();
        let jac = frame_jacobian(&chain, &mut data, q, frame, ReferenceFrame::LocalWorldAligned).clone();
        let mut out: Vec<String> = record.iter().map(str::to_string).collect();
        out.extend(tau.iter().chain(g.iter()).map(|x| fmt_f64(*x)));
        let t = pose.translation.vector;
        let quat = quaternion_w_positive(&pose);
        out.extend([t.x, t.y, t.z, quat.i, quat.j, quat.k, quat.w].map(fmt_f64));
        out.extend((0..n).flat_map(|r| (0..n).map(move |c| (r, c))).map(|(r, c)| fmt_f64(m[(r, c)])));
        out.extend((0..6).flat_map(|r| (0..n).map(move |c| (r, c))).map(|(r, c)| fmt_f64(jac[(r, c)])));
        if has_u {
            let u: Vec<f64> = u_cols.iter().map(|&i| cell(i)).collect::<Result<_, _>>()?;
            let u = Vector6::from_column_slice(&u);
            if u.norm() == 0.0 {
                bail!(BadInput(format!("{}: row {row}: direction (ux..wz) is zero", input.display())));
            }
            let li = crate::dynamics::op_space_inertia_inverse(&chain, &mut data, q, frame);
            out.push(fmt_f64(tov_a2(&jac, &u)));
            out.push(fmt_f64(tau.dot(&tau)));
            out.push(fmt_f64(effective_mass(&li, &u)));
        }
        rows.push(out);
    }

    write_atomic(&args.output, |w| {
        let mut wr = csv::Writer::from_writer(w);
        wr.write_record(&out_header)?;
        for r in &rows {
            wr.write_record(r)?;
        }
        wr.flush()
    })
    .with_context(|| "writing the dynamics output")?;
    Ok(rows.len())
}
