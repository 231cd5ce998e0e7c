//! Sets of grasp candidates beyond the scene's own: a dense set on the cuboid's
//! faces (`[grasp_space]` of the scene) and external files from a grasp planner.
//!
//! # Candidate files
//! Tool-frame poses in the object frame (origin at the object's centre, axes
//! along its edges; tool z = approach direction, tool y = closing direction), m.
//! - CSV with a header: `x,y,z,qx,qy,qz,qw` and optionally `id` (any column order;
//!   quaternions in ROS order, normalised if within 1e-3 of unit length).
//! - JSON: an array (or `{"grasps": [...]}`) of
//!   `{"id": "g1", "position": [x, y, z], "quaternion": [qx, qy, qz, qw]}`,
//!   with `"rpy": [r, p, y]` (rad, fixed axes X-Y-Z as in URDF) instead of the quaternion allowed.
//!
//! Errors name the file, the row (1-based, the header is line 1 of a CSV) and the field.

use std::path::Path;

use nalgebra::{Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::error::Error;
use crate::planning::grasp::Grasp;
use crate::planning::limits::Limits;
use crate::spatial::{pose_from_xyz_rpy, Pose};

/// Where candidates come from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GraspSource {
    /// The scene's `[grasps]` (the paper's 10).
    Scene,
    /// The dense set of the scene's `[grasp_space]`.
    Dense,
    /// A candidate file (`.csv` or `.json`).
    File(std::path::PathBuf),
}

/// Which candidates to run: `SOURCE[:IDS]` on the command line (`--grasps`).
///
/// SOURCE is `paper` (or `scene`: the scene's `[grasps]`), `dense` or a
/// candidate file; IDS a comma-separated list of labels or 1-based positions
/// in that set. A bare list of numbers (`1,4`) means `paper:1,4`. An id is
/// looked up first as a label (as written, or in its file-safe form
/// [`file_safe`], so `dense:top_close-x+_y=-0.035` names
/// `top close-x+ y=-0.035`), then as a position.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GraspSelection {
    /// The candidate set.
    pub source: GraspSource,
    /// The ids picked from it (`None`: all of it), in the order given.
    pub ids: Option<Vec<String>>,
}

impl Default for GraspSelection {
    /// The scene's grasps, all of them.
    fn default() -> GraspSelection {
        GraspSelection::scene()
    }
}

impl GraspSelection {
    /// The scene's grasps, all of them.
    #[must_use]
    pub fn scene() -> GraspSelection {
        GraspSelection { source: GraspSource::Scene, ids: None }
    }

    /// The scene's grasps with these numbers.
    #[must_use]
    pub fn scene_numbers(numbers: &[usize]) -> GraspSelection {
        GraspSelection { source: GraspSource::Scene, ids: Some(numbers.iter().map(usize::to_string).collect()) }
    }
}

impl std::str::FromStr for GraspSelection {
    type Err = String;
    /// `paper`, `dense`, a candidate file, each with an optional `:IDS`, or a
    /// comma-separated list of the scene's grasp numbers.
    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        let list = |ids: &str| -> Result<Vec<String>, String> {
            let ids: Vec<String> = ids.split(',').map(|t| t.trim().to_string()).collect();
            if ids.iter().any(String::is_empty) {
                return Err(format!("'{s}': an empty id in the list (ids are separated by single commas)"));
            }
            Ok(ids)
        };
        if !s.is_empty() && s.chars().all(|c| c.is_ascii_digit() || c == ',' || c == ' ') {
            return Ok(GraspSelection { source: GraspSource::Scene, ids: Some(list(s)?) });
        }
        let keyword = |k: &str| match k {
            "paper" | "scene" => Some(GraspSource::Scene),
            "dense" => Some(GraspSource::Dense),
            _ => None,
        };
        let is_file = |p: &str| {
            let l = p.to_ascii_lowercase();
            l.ends_with(".csv") || l.ends_with(".json")
        };
        if let Some(source) = keyword(s) {
            return Ok(GraspSelection { source, ids: None });
        }
        if is_file(s) {
            return Ok(GraspSelection { source: GraspSource::File(s.into()), ids: None });
        }
        if let Some((head, ids)) = s.rsplit_once(':') {
            let source = match keyword(head) {
                Some(k) => Some(k),
                None if is_file(head) => Some(GraspSource::File(head.into())),
                None => None,
            };
            if let Some(source) = source {
                return Ok(GraspSelection { source, ids: Some(list(ids)?) });
            }
        }
        Err(format!(
            "'{s}' is none of paper, dense, a .csv/.json candidate file (each optionally :ID,ID,...), or a list of grasp numbers"
        ))
    }
}

impl std::fmt::Display for GraspSelection {
    /// The selection as `--grasps` takes it (`FromStr` reads it back).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.source {
            GraspSource::Scene => write!(f, "paper")?,
            GraspSource::Dense => write!(f, "dense")?,
            GraspSource::File(p) => write!(f, "{}", p.display())?,
        }
        if let Some(ids) = &self.ids {
            write!(f, ":{}", ids.join(","))?;
        }
        Ok(())
    }
}

/// A label as a file name and a word to type: every character but ASCII
/// letters, digits and `-+=._` becomes `_` (`top close-x+ y=-0.035` ->
/// `top_close-x+_y=-0.035`).
#[must_use]
pub fn file_safe(label: &str) -> String {
    let s: String =
        label.chars().map(|c| if c.is_ascii_alphanumeric() || "-+=._".contains(c) { c } else { '_' }).collect();
    if s.is_empty() || s.starts_with('.') {
        format!("_{s}")
    } else {
        s
    }
}

/// The grasps of `all` that `ids` name (labels, their file-safe forms, or
/// 1-based positions), each once, in the order given; an error names the
/// first id that names none, and `set` (how the set is called in messages).
pub fn pick(all: &[Grasp], ids: &[String], set: &str) -> Result<Vec<Grasp>, String> {
    let mut out: Vec<Grasp> = Vec::with_capacity(ids.len());
    for id in ids {
        let by_label = all.iter().find(|g| g.label == *id).or_else(|| all.iter().find(|g| file_safe(&g.label) == *id));
        let g = match by_label {
            Some(g) => g,
            None => match id.parse::<usize>() {
                Ok(n) if (1..=all.len()).contains(&n) => &all[n - 1],
                Ok(n) => {
                    return Err(format!(
                        "there is no grasp {n}: {set} has grasps 1..{} (grasps count from 1)",
                        all.len()
                    ))
                }
                Err(_) => {
                    let some: Vec<&str> = all.iter().take(3).map(|g| g.label.as_str()).collect();
                    return Err(format!(
                        "no grasp of {set} is labelled '{id}' (its labels are like '{}'; or give a position 1..{})",
                        some.join("', '"),
                        all.len()
                    ));
                }
            },
        };
        if !out.iter().any(|x| x.number == g.number) {
            out.push(g.clone());
        }
    }
    Ok(out)
}

/// Faces the dense set approaches from (the bottom stands on the table).
pub const FACES: [&str; 5] = ["top", "+x", "-x", "+y", "-y"];

/// `[grasp_space]`: the dense candidate set.
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct GraspSpace {
    /// Distance between neighbouring grasp points along a face (m).
    pub spacing: f64,
    /// Depth of the tool frame below the approached face (m).
    pub depth: f64,
    /// Faces to approach: any of `top`, `+x`, `-x`, `+y`, `-y` (object axes).
    pub approaches: Vec<String>,
    /// Both finger orientations about the approach axis (tool y and −y along the
    /// closing axis: the same contacts, the wrist turned by π).
    pub both_flips: bool,
}

impl Default for GraspSpace {
    fn default() -> Self {
        GraspSpace {
            spacing: 0.01,
            depth: 0.05,
            approaches: FACES.iter().map(|s| s.to_string()).collect(),
            both_flips: true,
        }
    }
}

impl GraspSpace {
    pub(crate) fn validate(&self) -> Result<(), (&'static str, String)> {
        if !(self.spacing.is_finite() && self.spacing > 0.0) {
            return Err(("grasp_space.spacing", format!("must be a positive length (m), got {:?}", self.spacing)));
        }
        if !(self.depth.is_finite() && self.depth >= 0.0) {
            return Err(("grasp_space.depth", format!("must be a non-negative length (m), got {:?}", self.depth)));
        }
        if let Some(a) = self.approaches.iter().find(|a| !FACES.contains(&a.as_str())) {
            return Err(("grasp_space.approaches", format!("'{a}' is not one of {FACES:?}")));
        }
        Ok(())
    }

    /// How many candidates [`GraspSpace::candidates`] makes on a box of edge
    /// lengths `size`, computed without making them (as f64: a tiny spacing may
    /// imply more than fit in memory).
    #[must_use]
    pub fn count(&self, size: &Vector3<f64>, finger_width: f64) -> f64 {
        let h = size / 2.0;
        let flips = if self.both_flips { 2.0 } else { 1.0 };
        let mut total = 0.0;
        for face in FACES.iter().filter(|f| self.approaches.iter().any(|a| a == *f)) {
            let a = face_axis(face).0;
            let others: Vec<usize> = (0..3).filter(|&k| k != a).collect();
            for s in [others[1], others[0]] {
                let half_span = h[s] - finger_width / 2.0;
                if half_span >= 0.0 {
                    total += flips * ((2.0 * half_span / self.spacing + 1e-9).floor() + 1.0);
                }
            }
        }
        total
    }

    /// Candidates on a box of edge lengths `size`: for each approached face and
    /// each of its two in-plane axes as the closing axis, grasp points along the
    /// other in-plane axis at `spacing`, centred, keeping the fingers
    /// (`finger_width` wide) on the face; the tool frame `depth` inside the face.
    /// Numbered from 1 in a fixed order. The opening limit is not applied here:
    /// candidates too wide for the gripper are rejected by the feasibility filter, with the reason.
    ///
    /// Labels give the grasp point's offset with as many decimals as the
    /// spacing needs (at least 3), so no two candidates share a label.
    #[must_use]
    pub fn candidates(&self, size: &Vector3<f64>, finger_width: f64, pregrasp_distance: f64) -> Vec<Grasp> {
        self.candidates_until(size, finger_width, pregrasp_distance, || false).unwrap_or_default()
    }

    /// [`GraspSpace::candidates`], asking `stop` every 4096 candidates (for
    /// Ctrl-C on millions of them): `None` when it said stop.
    #[must_use]
    pub fn candidates_until(
        &self,
        size: &Vector3<f64>,
        finger_width: f64,
        pregrasp_distance: f64,
        stop: fn() -> bool,
    ) -> Option<Vec<Grasp>> {
        // On a box every line is one chord, centred on the box.
        self.grid_until((*size, Vector3::zeros()), finger_width, pregrasp_distance, stop, |_, _| vec![(0.0, None)])
    }

    /// The face grid of `[grasp_space]` on the sides of a box of `bounds`
    /// (extent, centre): per approached side, closing axis, flip and line,
    /// the grasps `chords` gives along the line — each the grasp point's
    /// offset along the closing axis from the line's point on the grid, and
    /// the part `#k` it names (`None`: no suffix). `None` when `stop` says so.
    fn grid_until(
        &self,
        bounds: (Vector3<f64>, Vector3<f64>),
        finger_width: f64,
        pregrasp_distance: f64,
        stop: fn() -> bool,
        chords: impl Fn(&Vector3<f64>, &Vector3<f64>) -> Vec<(f64, Option<usize>)>,
    ) -> Option<Vec<Grasp>> {
        let (extent, centre) = bounds;
        let digits = ((-self.spacing.log10()).ceil().max(0.0) as usize).clamp(3, 12);
        let h = extent / 2.0;
        let axis_name = ["x", "y", "z"];
        let mut out = Vec::new();
        for face in FACES.iter().filter(|f| self.approaches.iter().any(|a| a == *f)) {
            let (a, sign) = face_axis(face);
            let others: Vec<usize> = (0..3).filter(|&k| k != a).collect();
            for (c, s) in [(others[0], others[1]), (others[1], others[0])] {
                let half_span = h[s] - finger_width / 2.0;
                if half_span < 0.0 {
                    continue;
                }
                let n = (2.0 * half_span / self.spacing + 1e-9).floor() as usize + 1;
                for flip in if self.both_flips { &[1.0, -1.0][..] } else { &[1.0][..] } {
                    let z = -Vector3::ith(a, sign);
                    let y = Vector3::ith(c, *flip);
                    let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[y.cross(&z), y, z]));
                    for k in 0..n {
                        if out.len() % 4096 == 0 && stop() {
                            return None;
                        }
                        let u = (k as f64 - (n - 1) as f64 / 2.0) * self.spacing;
                        let mut p = centre;
                        p[a] = centre[a] + sign * (h[a] - self.depth);
                        p[s] = centre[s] + u;
                        for (offset, part) in chords(&p, &y) {
                            let mut q = p;
                            q[c] += y[c] * offset;
                            let mut label = format!(
                                "{face} close-{}{} {}={:+.digits$}",
                                axis_name[c],
                                if *flip > 0.0 { "+" } else { "-" },
                                axis_name[s],
                                p[s]
                            );
                            if let Some(j) = part {
                                label.push_str(&format!(" #{j}"));
                            }
                            let pose = Pose::from_parts(Translation3::from(q), rot);
                            out.push(Grasp::new(out.len() + 1, label, pose, pregrasp_distance));
                        }
                    }
                }
            }
        }
        Some(out)
    }
}

/// The friction coefficient of the antipodal sampler's cones when the scene's
/// `[gripper]` gives none.
pub const DEFAULT_CONE_FRICTION: f64 = 0.5;

impl GraspSpace {
    /// The dense set on any solid, by antipodal chords: for each approached
    /// side (`top`, `±x`, `±y`, object axes of the solid's bounding box) and
    /// each closing axis across it, the plane `depth` below the solid's extreme
    /// along the approach, lines along the closing axis at `spacing` across
    /// the other axis (inset by half the finger's width, as on a box), and
    /// the chords of each line through the solid (parry3d ray casts), the
    /// whole object across (first entry to last exit) and, on a concave
    /// solid, each part the line crosses, kept when both outward normals lie
    /// within the friction cone (`mu`) of the closing axis; the grasp point at
    /// the chord's middle. Widths are left to the
    /// feasibility filter, which names a grasp too wide or too narrow. On a
    /// box this is the face grid of [`GraspSpace::candidates`], point for
    /// point. Labels as there (the scanned coordinate in the object frame),
    /// with `#k` for the k-th part a line crosses on a concave solid; `None`
    /// when `stop` says so.
    #[allow(clippy::too_many_arguments)]
    pub fn antipodal_until(
        &self,
        query: &crate::engine::solid::SolidQuery,
        bounds: (Vector3<f64>, Vector3<f64>),
        finger_width: f64,
        mu: f64,
        pregrasp_distance: f64,
        stop: fn() -> bool,
    ) -> Option<Vec<Grasp>> {
        let reach = bounds.0.norm() + 1.0;
        let cone = 1.0 / mu.hypot(1.0);
        self.grid_until(bounds, finger_width, pregrasp_distance, stop, |p, y| {
            let chords = query.chords(p, y, reach);
            // The pads close from outside: on the line's first entry and last
            // exit (the whole object across); on a concave solid also on each
            // part the line crosses (a mug's wall, its handle).
            let outer = match (chords.first(), chords.last()) {
                (Some(a), Some(b)) if chords.len() > 1 => {
                    Some((a.enter, b.leave, a.normal_enter, b.normal_leave, None))
                }
                _ => None,
            };
            let many = chords.len() > 1;
            let parts = chords
                .iter()
                .enumerate()
                .map(|(j, c)| (c.enter, c.leave, c.normal_enter, c.normal_leave, many.then_some(j + 1)));
            outer
                .into_iter()
                .chain(parts)
                .filter(|(_, _, n0, n1, _)| -n0.dot(y) >= cone && n1.dot(y) >= cone)
                .map(|(enter, leave, _, _, part)| ((enter + leave) / 2.0, part))
                .collect()
        })
    }
}

/// The object axis a face is normal to, and the side.
fn face_axis(face: &str) -> (usize, f64) {
    match face {
        "top" => (2, 1.0),
        "+x" => (0, 1.0),
        "-x" => (0, -1.0),
        "+y" => (1, 1.0),
        _ => (1, -1.0),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonCandidate {
    #[serde(default)]
    id: Option<serde_json::Value>,
    position: [f64; 3],
    quaternion: Option<[f64; 4]>,
    rpy: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum JsonFile {
    List(Vec<serde_json::Value>),
    Wrapped { grasps: Vec<serde_json::Value> },
}

fn row_err(path: &Path, row: &str, reason: String) -> Error {
    Error::InvalidField { path: path.display().to_string(), field: row.to_string(), reason }
}

/// A unit quaternion from `[qx, qy, qz, qw]`, normalised if within 1e-3 of unit length
/// (a candidate file's rule; the Python bindings apply it to grasp arrays).
pub fn unit_quaternion(q: [f64; 4]) -> Result<UnitQuaternion<f64>, String> {
    if let Some(x) = q.iter().find(|x| !x.is_finite()) {
        return Err(format!("quaternion component {x} is not a finite number"));
    }
    let raw = Quaternion::new(q[3], q[0], q[1], q[2]);
    let n = raw.norm();
    if (n - 1.0).abs() > 1e-3 {
        return Err(format!("quaternion {q:?} has norm {n:.6}, not 1 (tolerance 1e-3)"));
    }
    Ok(UnitQuaternion::from_quaternion(raw))
}

/// A candidate file's text, read within the bound of [`load_candidate_file`].
pub fn read_candidate_text(path: &Path, limits: &Limits) -> Result<String, Error> {
    let cap = limits.candidates.saturating_mul(CANDIDATE_BYTES_PER_ROW);
    crate::input::read_text_bounded(path, cap, limits.allow_large)
        .map_err(|error| Error::Io { path: path.to_path_buf(), error })
}

fn pose_of(position: [f64; 3], rotation: Rotation3<f64>) -> Result<Pose, String> {
    if let Some(x) = position.iter().find(|x| !x.is_finite()) {
        return Err(format!("position component {x} is not a finite number"));
    }
    Ok(Pose::from_parts(Translation3::from(Vector3::from(position)), rotation))
}

/// Bytes a candidate file may hold per allowed row ([`Limits::candidates`]):
/// a row of a CSV is about 100 bytes, of a pretty-printed JSON about 300.
pub const CANDIDATE_BYTES_PER_ROW: u64 = 1024;

/// Load a candidate file (`.csv` or `.json`, see the module docs), with at most
/// `limits.candidates` rows; a file over `limits.candidates` x
/// `CANDIDATE_BYTES_PER_ROW` bytes is refused before it is read.
pub fn load_candidate_file(path: &Path, pregrasp_distance: f64, limits: &Limits) -> Result<Vec<Grasp>, Error> {
    let text = read_candidate_text(path, limits)?;
    let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let grasps = if is_json {
        parse_json(path, &text, pregrasp_distance, limits)?
    } else {
        parse_csv(path, &text, pregrasp_distance, limits)?
    };
    if grasps.is_empty() {
        return Err(row_err(path, "grasps", "the file holds no candidates".into()));
    }
    let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for (i, g) in grasps.iter().enumerate() {
        if let Some(first) = seen.insert(g.label.as_str(), i + 1) {
            return Err(row_err(
                path,
                &format!("row {}", i + 1),
                format!("id '{}' is the id of row {first} too: ids name one candidate each", g.label),
            ));
        }
    }
    Ok(grasps)
}

fn row_limit(path: &Path, rows: usize, limits: &Limits) -> Result<(), Error> {
    limits
        .check(&path.display().to_string(), "candidates", rows as f64, limits.candidates)
        .map_err(|r| row_err(path, "grasps", format!("the file {r}")))
}

fn parse_json(path: &Path, text: &str, pregrasp: f64, limits: &Limits) -> Result<Vec<Grasp>, Error> {
    let file: JsonFile = serde_json::from_str(text).map_err(|e| {
        row_err(
            path,
            "json",
            format!("{e} (expected an array of {{\"position\": [..], \"quaternion\": [..]}} objects)"),
        )
    })?;
    let rows = match file {
        JsonFile::List(v) | JsonFile::Wrapped { grasps: v } => v,
    };
    row_limit(path, rows.len(), limits)?;
    let mut out = Vec::with_capacity(rows.len());
    for (i, v) in rows.into_iter().enumerate() {
        let row = format!("grasp {} (index {i})", i + 1);
        let c: JsonCandidate = serde_json::from_value(v).map_err(|e| row_err(path, &row, e.to_string()))?;
        let rot = match (c.quaternion, c.rpy) {
            (Some(q), None) => {
                unit_quaternion(q).map_err(|r| row_err(path, &format!("{row}.quaternion"), r))?.to_rotation_matrix()
            }
            (None, Some(rpy)) => {
                if let Some(x) = rpy.iter().find(|x| !x.is_finite()) {
                    return Err(row_err(path, &format!("{row}.rpy"), format!("{x} is not a finite number")));
                }
                pose_from_xyz_rpy([0.0; 3], rpy).rotation
            }
            _ => return Err(row_err(path, &row, "give exactly one of \"quaternion\" and \"rpy\"".into())),
        };
        let pose = pose_of(c.position, rot).map_err(|r| row_err(path, &format!("{row}.position"), r))?;
        let label = match c.id {
            Some(serde_json::Value::String(s)) => s,
            Some(v) => v.to_string(),
            None => format!("file {}", i + 1),
        };
        out.push(Grasp::new(i + 1, label, pose, pregrasp));
    }
    Ok(out)
}

fn parse_csv(path: &Path, text: &str, pregrasp: f64, limits: &Limits) -> Result<Vec<Grasp>, Error> {
    let mut rd = csv::ReaderBuilder::new().trim(csv::Trim::All).comment(Some(b'#')).from_reader(text.as_bytes());
    let header = rd.headers().map_err(|e| row_err(path, "header", e.to_string()))?.clone();
    if let Some((i, h)) = header.iter().enumerate().find(|(i, h)| header.iter().take(*i).any(|x| x == *h)) {
        return Err(row_err(path, "header", format!("column '{h}' appears twice (column {})", i + 1)));
    }
    let col = |name: &str| header.iter().position(|h| h == name);
    let need = ["x", "y", "z", "qx", "qy", "qz", "qw"];
    let mut idx = [0usize; 7];
    for (k, name) in need.iter().enumerate() {
        idx[k] = col(name).ok_or_else(|| {
            row_err(path, "header", format!("no column '{name}' (need {}, optional id)", need.join(",")))
        })?;
    }
    if let Some(extra) = header.iter().find(|h| *h != "id" && !need.contains(h)) {
        return Err(row_err(path, "header", format!("unknown column '{extra}' (columns: id,{})", need.join(","))));
    }
    let id_col = col("id");
    // Count the rows first (without keeping them): over the limit, nothing is parsed.
    let rows = csv::ReaderBuilder::new().comment(Some(b'#')).from_reader(text.as_bytes()).records().count();
    row_limit(path, rows, limits)?;
    let mut out = Vec::with_capacity(rows);
    for (i, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| {
            let line = e.position().map_or(String::new(), |p| format!(" (line {})", p.line()));
            row_err(path, &format!("row {}{line}", i + 1), e.to_string())
        })?;
        let line = rec.position().map_or(0, csv::Position::line);
        let row = format!("row {} (line {line})", i + 1);
        let mut v = [0.0f64; 7];
        for (k, name) in need.iter().enumerate() {
            let cell = rec.get(idx[k]).unwrap_or("");
            v[k] = cell
                .parse::<f64>()
                .map_err(|_| row_err(path, &format!("{row}, column {name}"), format!("'{cell}' is not a number")))?;
            if !v[k].is_finite() {
                return Err(row_err(path, &format!("{row}, column {name}"), format!("{cell} is not a finite number")));
            }
        }
        let q = unit_quaternion([v[3], v[4], v[5], v[6]]).map_err(|r| row_err(path, &row, r))?;
        let pose = pose_of([v[0], v[1], v[2]], q.to_rotation_matrix()).map_err(|r| row_err(path, &row, r))?;
        let label =
            id_col.and_then(|c| rec.get(c)).filter(|s| !s.is_empty()).map_or(format!("file {}", i + 1), str::to_string);
        out.push(Grasp::new(i + 1, label, pose, pregrasp));
    }
    Ok(out)
}
