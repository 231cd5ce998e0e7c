//! A task: the object's motion from its pose at the grasp, as segments with
//! time laws (translations, turns, or both) or as timed poses from a file.
//!
//! ```toml
//! description = "lift, move, put down"
//! sample_rate = 50.0                 # waypoints per second (Hz)
//! [[segments]]
//! name = "lift"
//! translation = [0.0, 0.0, 0.10]     # m, base frame (of the pivot; default [0, 0, 0])
//! rotation = { axis = [1.0, 0.0, 0.0], angle_deg = 90.0, pivot = [0.0, 0.1, 0.0] }  # optional
//! duration = 1.5                     # s
//! time_law = "minimum_jerk"          # or "cubic", "trapezoidal"; default minimum_jerk
//! accel_fraction = 0.25              # trapezoidal only: the accelerating fraction of the duration
//! ```
//!
//! A segment moves its pivot `c` (the object-frame point `pivot` at the
//! segment's start, default the object frame's origin, the CoM) by
//! `s·translation` while the object turns by `s·angle` about `axis` (base
//! axes) through the moving pivot, `s(t)` from the time law: the object
//! frame's pose is `X(s) = T(c + s·d) · Rot(axis, s·A) · T(−c) · X_start`. A
//! translation along the axis makes it a screw. Or `path = "FILE"` instead of
//! segments (see [`crate::planning::path_file`]).

use nalgebra::{Rotation3, Translation3, Unit, Vector3, Vector6};
use serde::Deserialize;

use crate::error::Error;
use crate::planning::path_file::{JumpBounds, PathMotion};
use crate::planning::time_law::{TimeLaw, DEFAULT_ACCEL_FRACTION};
use crate::planning::{check_finite, field_err, parse_toml};
use crate::spatial::Pose;

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    #[serde(default)]
    description: String,
    sample_rate: f64,
    #[serde(default)]
    segments: Vec<SegmentFile>,
    path: Option<String>,
    relative: Option<bool>,
    max_speed: Option<f64>,
    max_turn_rate: Option<f64>,
    turn_length: Option<f64>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentFile {
    name: String,
    translation: Option<[f64; 3]>,
    rotation: Option<RotationFile>,
    duration: f64,
    #[serde(default)]
    time_law: TimeLaw,
    accel_fraction: Option<f64>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RotationFile {
    axis: [f64; 3],
    angle_deg: f64,
    pivot: Option<[f64; 3]>,
}

/// A segment's turn.
#[derive(Clone, Debug, PartialEq)]
pub struct Turn {
    /// Axis, base frame (unit).
    pub axis: Unit<Vector3<f64>>,
    /// Angle (rad), right-handed about the axis.
    pub angle: f64,
    /// The point it turns about, in the object frame at the segment's start (m).
    pub pivot: Vector3<f64>,
}

/// One segment of the object's motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Its name.
    pub name: String,
    /// Displacement of the pivot over the segment (the CoM's when nothing turns), base frame (m).
    pub translation: Vector3<f64>,
    /// The turn, if any.
    pub rotation: Option<Turn>,
    /// Duration (s).
    pub duration: f64,
    /// How the segment's parameter evolves.
    pub time_law: TimeLaw,
    /// The trapezoidal law's accelerating fraction of the duration.
    pub accel_fraction: f64,
}

impl Segment {
    /// `(s, ṡ, s̈)` at time `t` since the segment's start.
    #[must_use]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        self.time_law.eval_shaped(self.accel_fraction, t, self.duration)
    }

    /// The object frame's pose at parameter `s` of a turning segment from its
    /// pose `start` at the segment's start, and the pivot's position (base frame).
    fn turned(&self, start: &Pose, turn: &Turn, s: f64) -> (Pose, Vector3<f64>) {
        let c = start * nalgebra::Point3::from(turn.pivot);
        let r = Rotation3::from_axis_angle(&turn.axis, turn.angle * s);
        let pivot = c.coords + self.translation * s;
        let origin = pivot + r * (start.translation.vector - c.coords);
        (Pose::from_parts(Translation3::from(origin), r * start.rotation), pivot)
    }
}

/// The object's motion at one time: its pose, the twist and acceleration of
/// the object frame's origin (the CoM), and the direction of motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectState {
    /// `X_base_obj`.
    pub pose: Pose,
    /// `[v; ω]` of the object frame's origin, base axes (m/s, rad/s).
    pub twist: Vector6<f64>,
    /// `[a; α]`, the time derivative of `twist` (m/s², rad/s²).
    pub accel: Vector6<f64>,
    /// The path's tangent `[dp/ds; dθ/ds]` of the origin: the direction of
    /// motion, defined where the object is at rest (the segment's tangent; for a
    /// path file the twist at the phase's nearest row where it moves).
    pub tangent: Vector6<f64>,
    /// Index of the phase (segment) the time falls in.
    pub phase: usize,
}

/// A phase of a task: a segment, or a run of a path file's rows with one phase name.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    /// Its name.
    pub name: String,
    /// Start time (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
}

/// A validated task.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// File stem (`task1`), used in output names.
    pub name: String,
    /// One line about the task.
    pub description: String,
    /// Waypoints per second along the path (Hz).
    pub sample_rate: f64,
    /// Segments, in order (empty for a path task).
    pub segments: Vec<Segment>,
    /// The motion from a file (`path = "FILE"`), instead of segments.
    pub path: Option<PathMotion>,
    /// The length `L` (m) that weighs turning against moving in the direction of
    /// motion, `[v; ω] / |[v; L·ω]|`; `None`: the object's radius of gyration.
    pub turn_length: Option<f64>,
    /// The TOML text it came from (for reports and recordings).
    pub source_text: String,
    /// Where it came from (a path or `<embedded tasks/task1.toml>`), for messages.
    pub source: String,
}

impl Task {
    /// Parse and validate a task without a folder: a `path` task is refused (its
    /// file is relative to the task's). `name` is the task's short name,
    /// `source` names the file in messages.
    pub fn from_toml(text: &str, name: &str, source: &str) -> Result<Task, Error> {
        Task::from_toml_in(text, name, source, None)
    }

    /// Parse and validate; a `path` is read relative to `dir`.
    pub fn from_toml_in(text: &str, name: &str, source: &str, dir: Option<&std::path::Path>) -> Result<Task, Error> {
        let f: TaskFile = parse_toml(text, source)?;
        if !(f.sample_rate.is_finite() && f.sample_rate > 0.0) {
            return Err(field_err(
                source,
                "sample_rate",
                format!("must be a positive number of waypoints per second, got {:?}", f.sample_rate),
            ));
        }
        if let Some(l) = f.turn_length {
            if !(l.is_finite() && l > 0.0) {
                return Err(field_err(source, "turn_length", format!("must be a positive length (m), got {l:?}")));
            }
        }
        let path = match (&f.path, f.segments.is_empty()) {
            (Some(_), false) => {
                return Err(field_err(source, "path", "a task has segments or a path, not both"));
            }
            (None, true) => return Err(field_err(source, "segments", "a task needs at least one segment (or a path)")),
            (None, false) => {
                for k in ["relative", "max_speed", "max_turn_rate"] {
                    let given = match k {
                        "relative" => f.relative.is_some(),
                        "max_speed" => f.max_speed.is_some(),
                        _ => f.max_turn_rate.is_some(),
                    };
                    if given {
                        return Err(field_err(source, k, "applies to a path task only"));
                    }
                }
                None
            }
            (Some(file), true) => Some(read_path(&f, file, source, dir)?),
        };
        let mut segments = Vec::with_capacity(f.segments.len());
        for (i, s) in f.segments.into_iter().enumerate() {
            segments.push(segment(source, i, s)?);
        }
        let task = Task {
            name: name.to_string(),
            description: f.description,
            sample_rate: f.sample_rate,
            segments,
            path,
            turn_length: f.turn_length,
            source_text: text.to_string(),
            source: source.to_string(),
        };
        let total = task.duration();
        if total * f.sample_rate < 2.0 {
            return Err(field_err(
                source,
                "sample_rate",
                format!("{} Hz over {total} s gives fewer than 2 waypoints", f.sample_rate),
            ));
        }
        Ok(task)
    }

    /// Read a task file; its stem is the task's name.
    pub fn from_file(path: &std::path::Path) -> Result<Task, Error> {
        let text = crate::input::read_text_bounded(path, crate::input::MAX_TEXT_FILE_BYTES, false)
            .map_err(|error| Error::Io { path: path.to_path_buf(), error })?;
        let name = path.file_stem().map_or_else(|| "task".to_string(), |s| s.to_string_lossy().into_owned());
        let dir = path.parent().map(|p| if p.as_os_str().is_empty() { std::path::Path::new(".") } else { p });
        Task::from_toml_in(&text, &name, &path.display().to_string(), dir)
    }

    /// Total duration (s).
    #[must_use]
    pub fn duration(&self) -> f64 {
        match &self.path {
            Some(p) => p.duration(),
            None => self.segments.iter().map(|s| s.duration).sum(),
        }
    }

    /// The phases: the segments, or the path file's runs of one phase name.
    #[must_use]
    pub fn phases(&self) -> Vec<Phase> {
        match &self.path {
            Some(p) => {
                let total = p.duration();
                p.phase_names
                    .iter()
                    .enumerate()
                    .map(|(i, name)| {
                        let end = p.phase_starts.get(i + 1).copied().unwrap_or(total);
                        Phase { name: name.clone(), start: p.phase_starts[i], duration: end - p.phase_starts[i] }
                    })
                    .collect()
            }
            None => {
                let mut start = 0.0;
                self.segments
                    .iter()
                    .map(|s| {
                        let p = Phase { name: s.name.clone(), start, duration: s.duration };
                        start += s.duration;
                        p
                    })
                    .collect()
            }
        }
    }

    /// The name of phase `i`.
    #[must_use]
    pub fn phase_name(&self, i: usize) -> &str {
        match &self.path {
            Some(p) => &p.phase_names[i],
            None => &self.segments[i].name,
        }
    }

    /// Whether the object turns anywhere along the task.
    #[must_use]
    pub fn turns(&self) -> bool {
        match &self.path {
            Some(p) => p.turns(),
            None => self.segments.iter().any(|s| s.rotation.is_some()),
        }
    }

    /// The object's motion at time `t` (clamped to the task) from its pose
    /// `start` at the grasp. A boundary between phases belongs to the phase
    /// that starts there; the end to the last. Closed form: pose, twist and
    /// acceleration are exact derivatives of one another.
    #[must_use]
    pub fn state(&self, t: f64, start: &Pose) -> ObjectState {
        let t = t.clamp(0.0, self.duration());
        if let Some(p) = &self.path {
            return path_state(p, t, start);
        }
        // The start pose of segment i is `T(offset) · base`: translations add up in
        // `offset` (the order of the sums the paper's tasks were published with),
        // a turn restarts from its end pose.
        let (mut begin, mut offset, mut base) = (0.0, Vector3::zeros(), *start);
        let last = self.segments.len() - 1;
        for (i, seg) in self.segments.iter().enumerate() {
            let at = t < begin + seg.duration || i == last;
            let s = if at { seg.eval(t - begin) } else { (1.0, 0.0, 0.0) };
            let d = seg.translation;
            let Some(turn) = &seg.rotation else {
                if at {
                    let (v, a) = (d * s.1, d * s.2);
                    return ObjectState {
                        pose: Translation3::from(offset + d * s.0) * base,
                        twist: stack(&v, &Vector3::zeros()),
                        accel: stack(&a, &Vector3::zeros()),
                        tangent: stack(&d, &Vector3::zeros()),
                        phase: i,
                    };
                }
                offset += d;
                begin += seg.duration;
                continue;
            };
            let (now, pivot) = seg.turned(&(Translation3::from(offset) * base), turn, s.0);
            if at {
                let w_dir = turn.axis.into_inner() * turn.angle;
                let r = now.translation.vector - pivot;
                let (w, alpha) = (w_dir * s.1, w_dir * s.2);
                let v = d * s.1 + w.cross(&r);
                let a = d * s.2 + alpha.cross(&r) + w.cross(&w.cross(&r));
                return ObjectState {
                    pose: now,
                    twist: stack(&v, &w),
                    accel: stack(&a, &alpha),
                    tangent: stack(&(d + w_dir.cross(&r)), &w_dir),
                    phase: i,
                };
            }
            (offset, base) = (Vector3::zeros(), now);
            begin += seg.duration;
        }
        unreachable!("a task has at least one segment")
    }

    /// `ṡ/ṡ_max` of the segment `t` falls in, and its time derivative (a
    /// segment task; a path task's weight needs the turn length, see
    /// [`crate::planning::GraspPath`]).
    #[must_use]
    pub fn segment_speed_profile(&self, t: f64) -> (f64, f64) {
        let t = t.clamp(0.0, self.duration());
        let mut begin = 0.0;
        let last = self.segments.len().saturating_sub(1);
        for (i, seg) in self.segments.iter().enumerate() {
            if t < begin + seg.duration || i == last {
                let (_, ds, dds) = seg.eval(t - begin);
                let (_, peak, _) = seg.eval(seg.duration / 2.0);
                return (ds / peak, dds / peak);
            }
            begin += seg.duration;
        }
        (0.0, 0.0)
    }

    /// An absolute path file (not `relative`) must start where the object
    /// stands, `object` (within 1 mm and 0.01 rad): its rows are taken as a
    /// displacement from the first.
    pub fn check_start(&self, object: &Pose, scene: &str) -> Result<(), Error> {
        let Some(p) = self.path.as_ref().filter(|p| !p.relative) else {
            return Ok(());
        };
        let dp = (p.first.0 - object.translation.vector).norm();
        let dr = crate::spatial::log_so3((p.first.1 * object.rotation.inverse()).matrix()).norm();
        if dp > 1e-3 || dr > 1e-2 {
            let (a, b) = (p.first.0, object.translation.vector);
            return Err(field_err(
                &self.source,
                "path",
                format!(
                    "'{}' starts at ({:.4}, {:.4}, {:.4}) m, {dp:.4} m and {:.2}° from the object of {scene} at ({:.4}, {:.4}, {:.4}); an absolute path starts where the object stands (or give relative = true)",
                    p.file,
                    a.x,
                    a.y,
                    a.z,
                    dr.to_degrees(),
                    b.x,
                    b.y,
                    b.z
                ),
            ));
        }
        Ok(())
    }

    /// This task with every duration scaled by `k` (velocities by 1/k,
    /// accelerations by 1/k²).
    #[must_use]
    pub fn time_scaled(&self, k: f64) -> Task {
        let mut t = self.clone();
        for seg in &mut t.segments {
            seg.duration *= k;
        }
        if let Some(p) = &mut t.path {
            *p = p.time_scaled(k);
        }
        t
    }
}

/// `[a; b]`.
pub(crate) fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

fn path_state(p: &PathMotion, t: f64, start: &Pose) -> ObjectState {
    let here = p.state(t);
    let phase = p.phase_at(t);
    let pose = Pose::from_parts(Translation3::from(start.translation.vector + here.offset), here.turn * start.rotation);
    let twist = stack(&here.velocity, &here.angular_velocity);
    let accel = stack(&here.acceleration, &here.angular_acceleration);
    let tangent = if p.at_rest(&twist, phase) {
        p.nearest_moving(t, phase, |tw| !p.at_rest(tw, phase)).unwrap_or(twist)
    } else {
        twist
    };
    ObjectState { pose, twist, accel, tangent, phase }
}

fn segment(source: &str, i: usize, s: SegmentFile) -> Result<Segment, Error> {
    let field = |k: &str| format!("segments[{i}].{k}");
    let translation = s.translation.unwrap_or([0.0; 3]);
    check_finite(source, &field("translation"), &translation)?;
    if !(s.duration.is_finite() && s.duration > 0.0) {
        return Err(field_err(source, &field("duration"), format!("must be positive (s), got {:?}", s.duration)));
    }
    let accel_fraction = match (s.time_law, s.accel_fraction) {
        (TimeLaw::Trapezoidal, None) => DEFAULT_ACCEL_FRACTION,
        (TimeLaw::Trapezoidal, Some(f)) if f.is_finite() && f > 0.0 && f <= 0.5 => f,
        (TimeLaw::Trapezoidal, Some(f)) => {
            return Err(field_err(source, &field("accel_fraction"), format!("must lie in (0, 0.5], got {f:?}")));
        }
        (law, Some(_)) => {
            return Err(field_err(
                source,
                &field("accel_fraction"),
                format!("applies to time_law = \"trapezoidal\" only, not \"{}\"", law.name()),
            ));
        }
        (_, None) => DEFAULT_ACCEL_FRACTION,
    };
    let rotation = match s.rotation {
        None => None,
        Some(r) => {
            check_finite(source, &field("rotation.axis"), &r.axis)?;
            check_finite(source, &field("rotation.angle_deg"), &[r.angle_deg])?;
            let pivot = r.pivot.unwrap_or([0.0; 3]);
            check_finite(source, &field("rotation.pivot"), &pivot)?;
            let axis = Vector3::from(r.axis);
            if axis.norm() < 1e-9 {
                return Err(field_err(source, &field("rotation.axis"), format!("is zero: {:?}", r.axis)));
            }
            if r.angle_deg.abs() < 1e-9 {
                return Err(field_err(source, &field("rotation.angle_deg"), "is 0: leave the rotation out"));
            }
            Some(Turn { axis: Unit::new_normalize(axis), angle: r.angle_deg.to_radians(), pivot: Vector3::from(pivot) })
        }
    };
    let translation = Vector3::from(translation);
    if translation.norm() < 1e-9 && rotation.is_none() {
        return Err(field_err(
            source,
            &field("translation"),
            format!("segment '{}' does not move the object: {:?} and no rotation", s.name, translation.as_slice()),
        ));
    }
    Ok(Segment { name: s.name, translation, rotation, duration: s.duration, time_law: s.time_law, accel_fraction })
}

fn read_path(f: &TaskFile, file: &str, source: &str, dir: Option<&std::path::Path>) -> Result<PathMotion, Error> {
    let Some(dir) = dir else {
        return Err(field_err(source, "path", format!("'{file}': a path task must be read from a file")));
    };
    let bounds = JumpBounds { speed: f.max_speed.unwrap_or(3.0), turn_rate: f.max_turn_rate.unwrap_or(10.0) };
    for (k, x) in [("max_speed", bounds.speed), ("max_turn_rate", bounds.turn_rate)] {
        if !(x.is_finite() && x > 0.0) {
            return Err(field_err(source, k, format!("must be positive, got {x:?}")));
        }
    }
    let full = dir.join(file);
    let text = crate::input::read_text_bounded(&full, crate::input::MAX_TEXT_FILE_BYTES, false)
        .map_err(|error| Error::Io { path: full.clone(), error })?;
    let mut path = PathMotion::parse(&full.display().to_string(), text, f.relative.unwrap_or(false), bounds)?;
    path.file = file.to_string();
    Ok(path)
}
