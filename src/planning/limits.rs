//! Bounds on every size an input controls, checked before anything is
//! allocated or written: a task's waypoints, a simulated run's steps, the
//! `reach` grid, the dense candidate set, a candidate file's rows, the scene's
//! grasps, the IK's iteration budget, and `robust`'s samples. Over a limit is a
//! [`BadInput`] naming the field, the size it implies and the limit (exit 2);
//! `--allow-large` lifts every limit (the size is still printed).

use crate::error::BadInput;

/// The limits; [`Limits::default`] is generous enough for real work.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Waypoints of one path (task, descent or retreat) at the task's sample rate; default 10⁶.
    pub waypoints: u64,
    /// Control steps of one simulated run; default 10⁷ (about 2.8 h of simulated time at 1 kHz).
    pub sim_steps: u64,
    /// Object positions of a `reach` scan; default 10⁴.
    pub reach_points: u64,
    /// Candidates of the dense set, a candidate file, or the scene's `[grasps] count`; default 10⁵.
    pub candidates: u64,
    /// IK iterations of one pose solve over all its seeds (`max_iterations · (1 + restarts)`); default 10⁷.
    pub ik_iterations: u64,
    /// Samples x grasps x tasks of a `robust` study; default 10⁷.
    pub samples: u64,
    /// RK4 substeps between two waypoints (`[ik] substeps`); default 1000.
    pub substeps: u64,
    /// Cells of a `dynamics` output (rows x columns, the columns growing with
    /// n² for M); default 2·10⁷ (about 400 MB of CSV).
    pub dynamics_cells: u64,
    /// Bytes of a `dynamics` input; default 1 GiB.
    pub state_file_bytes: u64,
    /// Lift every limit (`--allow-large`): sizes over a limit are reported, not refused.
    pub allow_large: bool,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            waypoints: 1_000_000,
            sim_steps: 10_000_000,
            reach_points: 10_000,
            candidates: 100_000,
            ik_iterations: 10_000_000,
            samples: 10_000_000,
            substeps: 1_000,
            dynamics_cells: 20_000_000,
            state_file_bytes: 1 << 30,
            allow_large: false,
        }
    }
}

impl Limits {
    /// Every limit lifted.
    #[must_use]
    pub fn unlimited() -> Limits {
        Limits { allow_large: true, ..Limits::default() }
    }

    /// Check `size` (how many `what` the input `field` implies) against
    /// `limit`. Over it: `Err(reason)` naming the size and the limit, or with
    /// `allow_large` a note on stderr and `Ok`.
    pub fn check(&self, field: &str, what: &str, size: f64, limit: u64) -> Result<(), String> {
        if size.is_finite() && size <= limit as f64 {
            return Ok(());
        }
        let shown = if size.is_finite() { format!("{size:.0}") } else { "unboundedly many".to_string() };
        if self.allow_large && size.is_finite() {
            eprintln!("postgrasp: {field}: {shown} {what}, over the limit of {limit} (allowed by --allow-large)");
            return Ok(());
        }
        Err(format!(
            "implies {shown} {what}, over the limit of {limit}{}",
            if size.is_finite() { " (--allow-large lifts it)" } else { "" }
        ))
    }

    /// [`Limits::check`] as a [`BadInput`] that names `field`.
    pub fn check_input(&self, field: &str, what: &str, size: f64, limit: u64) -> Result<(), BadInput> {
        self.check(field, what, size, limit).map_err(|r| BadInput(format!("{field}: {r}")))
    }
}
