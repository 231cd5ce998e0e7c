//! A task: the object's CoM path from its start pose, as straight segments
//! with time laws, orientation held (the paper's pure translations).
//!
//! ```toml
//! description = "lift, move, put down"
//! sample_rate = 50.0                 # waypoints per second (Hz)
//! [[segments]]
//! name = "lift"
//! translation = [0.0, 0.0, 0.10]     # m, base frame
//! duration = 1.5                     # s
//! time_law = "minimum_jerk"          # or "cubic"; default minimum_jerk
//! ```

use nalgebra::Vector3;
use serde::Deserialize;

use crate::error::Error;
use crate::planning::time_law::TimeLaw;
use crate::planning::{check_finite, field_err, parse_toml};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    #[serde(default)]
    description: String,
    sample_rate: f64,
    segments: Vec<SegmentFile>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentFile {
    name: String,
    translation: [f64; 3],
    duration: f64,
    #[serde(default)]
    time_law: TimeLaw,
}

/// One straight segment of the object's path.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Its name.
    pub name: String,
    /// Displacement of the object's CoM over the segment, base frame (m).
    pub translation: Vector3<f64>,
    /// Duration (s).
    pub duration: f64,
    /// How the segment's parameter evolves.
    pub time_law: TimeLaw,
}

/// Where the object's CoM is along a task at one time, base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Displacement {
    /// Displacement from the start (m).
    pub offset: Vector3<f64>,
    /// Velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Acceleration (m/s²).
    pub acceleration: Vector3<f64>,
    /// Index of the segment the time falls in.
    pub segment: usize,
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
    /// Straight segments, in order.
    pub segments: Vec<Segment>,
    /// The TOML text it came from (for reports and recordings).
    pub source_text: String,
    /// Where it came from (a path or `<embedded tasks/task1.toml>`), for messages.
    pub source: String,
}

impl Task {
    /// Parse and validate; `name` is the task's short name, `source` names the file in messages.
    pub fn from_toml(text: &str, name: &str, source: &str) -> Result<Task, Error> {
        let f: TaskFile = parse_toml(text, source)?;
        if !(f.sample_rate.is_finite() && f.sample_rate > 0.0) {
            return Err(field_err(
                source,
                "sample_rate",
                format!("must be a positive number of waypoints per second, got {:?}", f.sample_rate),
            ));
        }
        if f.segments.is_empty() {
            return Err(field_err(source, "segments", "a task needs at least one segment"));
        }
        let mut segments = Vec::with_capacity(f.segments.len());
        for (i, s) in f.segments.into_iter().enumerate() {
            let field = |k: &str| format!("segments[{i}].{k}");
            check_finite(source, &field("translation"), &s.translation)?;
            if !(s.duration.is_finite() && s.duration > 0.0) {
                return Err(field_err(
                    source,
                    &field("duration"),
                    format!("must be positive (s), got {:?}", s.duration),
                ));
            }
            let translation = Vector3::from(s.translation);
            if translation.norm() < 1e-9 {
                return Err(field_err(
                    source,
                    &field("translation"),
                    format!("segment '{}' does not move the object: {:?}", s.name, s.translation),
                ));
            }
            segments.push(Segment { name: s.name, translation, duration: s.duration, time_law: s.time_law });
        }
        let total: f64 = segments.iter().map(|s| s.duration).sum();
        if total * f.sample_rate < 2.0 {
            return Err(field_err(
                source,
                "sample_rate",
                format!("{} Hz over {total} s gives fewer than 2 waypoints", f.sample_rate),
            ));
        }
        Ok(Task {
            name: name.to_string(),
            description: f.description,
            sample_rate: f.sample_rate,
            segments,
            source_text: text.to_string(),
            source: source.to_string(),
        })
    }

    /// Read a task file; its stem is the task's name.
    pub fn from_file(path: &std::path::Path) -> Result<Task, Error> {
        let text = crate::input::read_text_bounded(path, crate::input::MAX_TEXT_FILE_BYTES, false)
            .map_err(|error| Error::Io { path: path.to_path_buf(), error })?;
        let name = path.file_stem().map_or_else(|| "task".to_string(), |s| s.to_string_lossy().into_owned());
        Task::from_toml(&text, &name, &path.display().to_string())
    }

    /// Total duration (s).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(|s| s.duration).sum()
    }

    /// Object CoM displacement from the start, its velocity and acceleration at
    /// time `t`, and the index of the segment `t` falls in (a boundary belongs to
    /// the segment that starts there; the end to the last).
    #[must_use]
    pub fn displacement(&self, t: f64) -> Displacement {
        let mut start = 0.0;
        let mut offset = Vector3::zeros();
        let last = self.segments.len() - 1;
        for (i, seg) in self.segments.iter().enumerate() {
            if t < start + seg.duration || i == last {
                let (s, ds, dds) = seg.time_law.eval(t - start, seg.duration);
                return Displacement {
                    offset: offset + seg.translation * s,
                    velocity: seg.translation * ds,
                    acceleration: seg.translation * dds,
                    segment: i,
                };
            }
            offset += seg.translation;
            start += seg.duration;
        }
        unreachable!("a task has at least one segment")
    }
}
