//! A post-grasp motion from a file of timed poses (a demonstration, a planner's
//! output): `t,x,y,z,qx,qy,qz,qw[,phase]`, the object frame's pose in the base
//! frame (or, with `relative = true`, its displacement from the pose at the
//! grasp: a position offset in base axes and a rotation `ΔR` applied in base
//! axes, `R = ΔR·R₀`), at any increasing sampling.
//!
//! The rows become a displacement from the first row (so an absolute file
//! must start where the scene's object stands) and are interpolated by clamped
//! cubic splines ([`Spline`]): the position offset per coordinate, the rotation
//! through its log map `r = log(ΔR)` (a rotation vector, base axes) per
//! component. Both are C² and at rest at the first and last row. The angular
//! velocity and acceleration are exact derivatives of `ΔR = exp(r)`:
//! `ω = J(r)·ṙ`, `α = J(r)·r̈ + J̇(r)·ṙ` with `J` the left Jacobian of SO(3).
//! The log map limits a file to turns below [`MAX_TURN_DEG`] from its first row.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

use crate::error::Error;
use crate::planning::field_err;
use crate::planning::spline::Spline;
use crate::spatial::log_so3;

/// The largest turn from the first row a path file may make (deg): the log map
/// is continuous below 180°, ill-conditioned near it.
pub const MAX_TURN_DEG: f64 = 170.0;
/// A quaternion farther than this from unit length is an error, not rounding.
pub const QUATERNION_TOLERANCE: f64 = 1e-3;
/// Below this fraction of its phase's peak speed a path is at rest, and its
/// direction of motion is that of the nearest row in the phase that moves.
pub const REST_FRACTION: f64 = 1e-3;
/// Rows a path file may have.
pub const MAX_ROWS: usize = 1_000_000;

/// Bounds on the speed between two rows; a faster jump is a glitch in the data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JumpBounds {
    /// m/s.
    pub speed: f64,
    /// rad/s.
    pub turn_rate: f64,
}

/// The interpolated displacement of the object from its pose at the grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct PathMotion {
    /// The file as named in the task (relative to the task file).
    pub file: String,
    /// Its text as read (for digests and recordings).
    pub text: String,
    /// Whether the rows were relative to the pose at the grasp.
    pub relative: bool,
    /// Row times, shifted so the first is 0 (s).
    pub times: Vec<f64>,
    /// The phase of each row (index into `phase_names`).
    pub row_phase: Vec<usize>,
    /// Phase names, in order (a name that returns later is a new phase).
    pub phase_names: Vec<String>,
    /// Start time of each phase (s).
    pub phase_starts: Vec<f64>,
    /// The first row's pose (an absolute file's; identity for a relative one).
    pub first: (Vector3<f64>, Rotation3<f64>),
    /// The object's twist `[v; ω]` at each row (base axes).
    pub row_twist: Vec<nalgebra::Vector6<f64>>,
    /// The largest `|[v; ω]|` over each phase's rows.
    pub phase_peak: Vec<f64>,
    offsets: Vec<Vector3<f64>>,
    turns: Vec<Vector3<f64>>,
    position: [Spline; 3],
    rotation: [Spline; 3],
}

/// The object's displacement at one time: position offset, rotation `ΔR`,
/// their rates `(v, ω)` and accelerations `(a, α)`, base axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathState {
    /// Position offset (m).
    pub offset: Vector3<f64>,
    /// Rotation `ΔR` applied in base axes.
    pub turn: Rotation3<f64>,
    /// Velocity of the object frame's origin (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Acceleration of the origin (m/s²).
    pub acceleration: Vector3<f64>,
    /// Angular acceleration (rad/s²).
    pub angular_acceleration: Vector3<f64>,
}

impl PathMotion {
    /// Parse the CSV `text` of `file` (named in errors with its row, the header
    /// being row 1).
    pub fn parse(file: &str, text: String, relative: bool, bounds: JumpBounds) -> Result<PathMotion, Error> {
        let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| field_err(file, "header", format!("cannot read: {e}")))?
            .iter()
            .map(str::to_string)
            .collect();
        let names = ["t", "x", "y", "z", "qx", "qy", "qz", "qw"];
        let mut cols = [0usize; 8];
        for (c, name) in cols.iter_mut().zip(names) {
            *c = header.iter().position(|h| h == name).ok_or_else(|| {
                field_err(file, "header", format!("missing column '{name}' (needs t,x,y,z,qx,qy,qz,qw[,phase])"))
            })?;
        }
        if let Some(h) = header.iter().find(|h| !names.contains(&h.as_str()) && h.as_str() != "phase") {
            return Err(field_err(file, "header", format!("unknown column '{h}' (t,x,y,z,qx,qy,qz,qw[,phase])")));
        }
        let phase_col = header.iter().position(|h| h == "phase");
        let (mut times, mut pos, mut rot) = (Vec::new(), Vec::new(), Vec::new());
        let (mut phase_names, mut phase_starts, mut row_phase) = (Vec::<String>::new(), Vec::new(), Vec::new());
        for (i, rec) in reader.records().enumerate() {
            let row = i + 2;
            let here = |reason: String| field_err(file, &format!("row {row}"), reason);
            let rec = rec.map_err(|e| here(format!("cannot read: {e}")))?;
            if times.len() == MAX_ROWS {
                return Err(here(format!("more than {MAX_ROWS} rows")));
            }
            let mut v = [0.0; 8];
            for ((x, &c), name) in v.iter_mut().zip(&cols).zip(names) {
                let cell = rec.get(c).unwrap_or("");
                *x = cell.parse::<f64>().map_err(|_| here(format!("{name} = '{cell}' is not a number")))?;
                if !x.is_finite() {
                    return Err(here(format!("{name} = {x:?} is not finite")));
                }
            }
            let q = nalgebra::Quaternion::new(v[7], v[4], v[5], v[6]);
            if (q.norm() - 1.0).abs() > QUATERNION_TOLERANCE {
                return Err(here(format!(
                    "quaternion (qx,qy,qz,qw) = ({}, {}, {}, {}) has length {:?}, not 1 (within {QUATERNION_TOLERANCE})",
                    v[4],
                    v[5],
                    v[6],
                    v[7],
                    q.norm()
                )));
            }
            let r = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
            let p = Vector3::new(v[1], v[2], v[3]);
            if let (Some(&t0), Some(p0), Some(r0)) = (times.last(), pos.last(), rot.last()) {
                let dt: f64 = v[0] - t0;
                if dt <= 0.0 {
                    return Err(here(format!("t = {:?} does not increase (the row before has t = {t0:?})", v[0])));
                }
                let (p0, r0): (&Vector3<f64>, &Rotation3<f64>) = (p0, r0);
                let speed = (p - p0).norm() / dt;
                if speed > bounds.speed {
                    return Err(here(format!(
                        "jumps {:.4} m in {dt:?} s ({speed:.3} m/s, above max_speed = {} m/s)",
                        (p - p0).norm(),
                        bounds.speed
                    )));
                }
                let turn = log_so3((r * r0.inverse()).matrix()).norm() / dt;
                if turn > bounds.turn_rate {
                    return Err(here(format!(
                        "turns {:.2}° in {dt:?} s ({turn:.3} rad/s, above max_turn_rate = {} rad/s)",
                        log_so3((r * r0.inverse()).matrix()).norm().to_degrees(),
                        bounds.turn_rate
                    )));
                }
            }
            let phase = match phase_col {
                Some(c) => rec.get(c).unwrap_or("").to_string(),
                None => "path".to_string(),
            };
            if phase.is_empty() {
                return Err(here("the phase is empty".into()));
            }
            if phase_names.last() != Some(&phase) {
                phase_names.push(phase);
                phase_starts.push(v[0]);
            }
            row_phase.push(phase_names.len() - 1);
            times.push(v[0]);
            pos.push(p);
            rot.push(r);
        }
        if relative && (pos[0].norm() > 1e-9 || log_so3(rot[0].matrix()).norm() > 1e-9) {
            return Err(field_err(
                file,
                "row 2",
                format!(
                    "a relative path starts at the grasp: the first row must be 0,0,0 and the identity, got ({}, {}, {}) turned {:.3e} rad",
                    pos[0].x,
                    pos[0].y,
                    pos[0].z,
                    log_so3(rot[0].matrix()).norm()
                ),
            ));
        }
        if times.len() < 4 {
            return Err(field_err(file, "rows", format!("{} rows: a path needs at least 4", times.len())));
        }
        let t0 = times[0];
        for t in times.iter_mut().chain(phase_starts.iter_mut()) {
            *t -= t0;
        }
        let (p_first, r_first) = (pos[0], rot[0]);
        // Relative rows are displacements already; absolute ones become displacements from the first row.
        let (offsets, turns): (Vec<Vector3<f64>>, Vec<Vector3<f64>>) =
            pos.iter().zip(&rot).map(|(p, r)| (p - p_first, log_so3((r * r_first.inverse()).matrix()))).unzip();
        if let Some(k) = turns.iter().position(|r| r.norm().to_degrees() > MAX_TURN_DEG) {
            return Err(field_err(
                file,
                &format!("row {}", k + 2),
                format!(
                    "turns {:.1}° from the first row; a path file may turn at most {MAX_TURN_DEG}° (split the motion)",
                    turns[k].norm().to_degrees()
                ),
            ));
        }
        let first = if relative { (Vector3::zeros(), Rotation3::identity()) } else { (p_first, r_first) };
        let (position, rotation) = splines(&times, &offsets, &turns);
        let mut path = PathMotion {
            file: file.to_string(),
            text,
            relative,
            times,
            row_phase,
            phase_names,
            phase_starts,
            first,
            row_twist: Vec::new(),
            phase_peak: Vec::new(),
            offsets,
            turns,
            position,
            rotation,
        };
        path.set_row_twists();
        Ok(path)
    }

    fn set_row_twists(&mut self) {
        self.row_twist = self.times.iter().map(|&t| self.state_twist(t)).collect();
        self.phase_peak = vec![0.0; self.phase_names.len()];
        for (tw, &ph) in self.row_twist.iter().zip(&self.row_phase) {
            self.phase_peak[ph] = self.phase_peak[ph].max(tw.norm());
        }
    }

    /// Whether the twist `[v; ω]` at a time of phase `phase` counts as rest for
    /// the direction of motion: below [`REST_FRACTION`] of the phase's peak
    /// (Euclidean, m/s and rad/s). There the interpolant's own error (about
    /// 1e-7 of the peak for a 200 Hz file of a smooth motion) would set the direction.
    #[must_use]
    pub fn at_rest(&self, twist: &nalgebra::Vector6<f64>, phase: usize) -> bool {
        twist.norm() < REST_FRACTION * self.phase_peak[phase]
    }

    /// The object's twist `[v; ω]` at `t`.
    #[must_use]
    pub fn state_twist(&self, t: f64) -> nalgebra::Vector6<f64> {
        let s = self.state(t);
        let (v, w) = (s.velocity, s.angular_velocity);
        nalgebra::Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
    }

    /// Whether the rows turn the object at all.
    #[must_use]
    pub fn turns(&self) -> bool {
        self.turns.iter().any(|r| r.norm() > 0.0)
    }

    /// The same motion `k` times slower (`k > 1`) or faster: every time scaled by `k`.
    #[must_use]
    pub fn time_scaled(&self, k: f64) -> PathMotion {
        let mut p = self.clone();
        for t in p.times.iter_mut().chain(p.phase_starts.iter_mut()) {
            *t *= k;
        }
        (p.position, p.rotation) = splines(&p.times, &p.offsets, &p.turns);
        p.set_row_twists();
        p
    }

    /// The object's twist at the row nearest `t` in phase `phase` where
    /// `moving(twist)` holds (the earlier on a tie); `None` if it never moves.
    #[must_use]
    pub fn nearest_moving(
        &self,
        t: f64,
        phase: usize,
        moving: impl Fn(&nalgebra::Vector6<f64>) -> bool,
    ) -> Option<nalgebra::Vector6<f64>> {
        let mut best: Option<(f64, usize)> = None;
        for (k, (&tk, &ph)) in self.times.iter().zip(&self.row_phase).enumerate() {
            if ph == phase && moving(&self.row_twist[k]) {
                let d = (tk - t).abs();
                if best.is_none_or(|(b, _)| d < b) {
                    best = Some((d, k));
                }
            }
        }
        best.map(|(_, k)| self.row_twist[k])
    }

    /// Duration from the first row to the last (s).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// The phase `t` falls in: the last phase starting at or before it.
    #[must_use]
    pub fn phase_at(&self, t: f64) -> usize {
        self.phase_starts.iter().rposition(|&s| s <= t).unwrap_or(0)
    }

    /// The interpolated displacement at `t` (clamped to the file's span).
    #[must_use]
    pub fn state(&self, t: f64) -> PathState {
        let ev = |s: &[Spline; 3]| {
            let (a, b, c) = (s[0].eval(t), s[1].eval(t), s[2].eval(t));
            (Vector3::new(a.0, b.0, c.0), Vector3::new(a.1, b.1, c.1), Vector3::new(a.2, b.2, c.2))
        };
        let (offset, velocity, acceleration) = ev(&self.position);
        let (r, dr, ddr) = ev(&self.rotation);
        let (angular_velocity, angular_acceleration) = so3_rates(&r, &dr, &ddr);
        PathState { offset, turn: Rotation3::new(r), velocity, angular_velocity, acceleration, angular_acceleration }
    }
}

fn splines(times: &[f64], offsets: &[Vector3<f64>], turns: &[Vector3<f64>]) -> ([Spline; 3], [Spline; 3]) {
    let spline = |f: &dyn Fn(usize) -> f64| Spline::clamped(times, &(0..times.len()).map(f).collect::<Vec<_>>());
    (
        [spline(&|k| offsets[k].x), spline(&|k| offsets[k].y), spline(&|k| offsets[k].z)],
        [spline(&|k| turns[k].x), spline(&|k| turns[k].y), spline(&|k| turns[k].z)],
    )
}

/// `Σ_{k≥0} (−1)^k c_k θ^{2k}` with `c_k` from `coef(k)`, seven terms (small θ).
fn series(theta2: f64, coef: impl Fn(u32) -> f64) -> f64 {
    let (mut sum, mut pow) = (0.0, 1.0);
    for k in 0..7 {
        sum += if k % 2 == 0 { 1.0 } else { -1.0 } * coef(k) * pow;
        pow *= theta2;
    }
    sum
}

fn factorial(n: u32) -> f64 {
    (1..=n).map(f64::from).product()
}

/// The angular velocity and acceleration (base axes) of `R(t) = exp(r(t))` from
/// `r, ṙ, r̈`: `ω = ṙ + a·r×ṙ + b·r×(r×ṙ)` with `a = (1−cos θ)/θ²`,
/// `b = (θ−sin θ)/θ³` (the left Jacobian of SO(3)); `α` its exact derivative.
/// Power series below θ = 0.2, where the closed forms cancel.
#[must_use]
pub fn so3_rates(r: &Vector3<f64>, dr: &Vector3<f64>, ddr: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let theta2 = r.norm_squared();
    let theta = theta2.sqrt();
    // a, b and (da/dθ)/θ, (db/dθ)/θ.
    let (a, b, da, db) = if theta < 0.2 {
        (
            series(theta2, |k| 1.0 / factorial(2 * k + 2)),
            series(theta2, |k| 1.0 / factorial(2 * k + 3)),
            -series(theta2, |k| f64::from(2 * k + 2) / factorial(2 * k + 4)),
            -series(theta2, |k| f64::from(2 * k + 2) / factorial(2 * k + 5)),
        )
    } else {
        let (s, c) = theta.sin_cos();
        let t4 = theta2 * theta2;
        (
            (1.0 - c) / theta2,
            (theta - s) / (theta2 * theta),
            (theta * s - 2.0 * (1.0 - c)) / t4,
            (3.0 * s - 2.0 * theta - theta * c) / (t4 * theta),
        )
    };
    let rxd = r.cross(dr);
    let w = dr + rxd * a + r.cross(&rxd) * b;
    let rate = r.dot(dr);
    let rxdd = r.cross(ddr);
    let alpha =
        ddr + rxdd * a + r.cross(&rxdd) * b + rxd * (da * rate) + r.cross(&rxd) * (db * rate) + dr.cross(&rxd) * b;
    (w, alpha)
}
