//! The objectives a grasp is compared on and the one shape of their values
//! ([`Values`], indexed by [`Objective`]); the one normalisation (a value over
//! the largest of its set), the one cost (the normalised value, or one minus
//! it for the maximised TOV) and the one best-of; and the paper's comparison
//! of one task's grasps ([`select`]): the best grasp per objective and whether
//! the objectives conflict. A new objective is one arm of [`Objective`] plus
//! its metric.

use serde::{Deserialize, Serialize};

/// Which scalar of a metric the comparison uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Norm {
    /// `∫ f ds` (the paper's equations).
    Integral,
    /// `sqrt(∫ f² ds)` (the paper's figure caption).
    L2,
}

/// An objective a grasp is compared on, by its name everywhere (`--objectives`,
/// reports, CSV columns).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Task-oriented velocity manipulability `H_TOV` (maximised).
    Tov,
    /// Joint torque effort of arm + object `H_TME` (minimised).
    Tme,
    /// Effective mass along the motion `H_TEM` (minimised).
    Tem,
    /// Grip load: the largest squeeze force the grasp needs over the one available (minimised).
    Grip,
    /// The shortest task duration within the permissible speed near people (minimised).
    SafeTime,
}

impl Objective {
    /// The paper's three objectives, the default.
    pub const PAPER: [Objective; 3] = [Objective::Tov, Objective::Tme, Objective::Tem];
    /// Every objective.
    pub const ALL: [Objective; 5] =
        [Objective::Tov, Objective::Tme, Objective::Tem, Objective::Grip, Objective::SafeTime];

    /// Its name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Objective::Tov => "tov",
            Objective::Tme => "tme",
            Objective::Tem => "tem",
            Objective::Grip => "grip",
            Objective::SafeTime => "safe_time",
        }
    }

    /// Whether larger values are better (only TOV); the minimised cost is then `1 − v/max`.
    #[must_use]
    pub fn maximised(self) -> bool {
        self == Objective::Tov
    }

    /// The minimised cost of value `v` in a set whose largest value is `max`:
    /// [`normalised`], or one minus it for a maximised objective.
    #[must_use]
    pub fn cost(self, v: f64, max: f64) -> f64 {
        let n = normalised(v, max);
        if self.maximised() {
            1.0 - n
        } else {
            n
        }
    }

    /// Whether `a` is a better value of it than `b`.
    #[must_use]
    pub fn better(self, a: f64, b: f64) -> bool {
        if self.maximised() {
            a > b
        } else {
            a < b
        }
    }

    /// The minimised cost's label in figures.
    #[must_use]
    pub fn cost_label(self) -> &'static str {
        match self {
            Objective::Tov => "1 − H_TOV/max",
            Objective::Tme => "H_TME/max",
            Objective::Tem => "H_TEM/max",
            Objective::Grip => "grip load/max",
            Objective::SafeTime => "safe_time/max",
        }
    }

    /// A comma-separated list of two or more distinct objective names, in the order given.
    pub fn parse_list(s: &str) -> Result<Vec<Objective>, String> {
        let mut out: Vec<Objective> = Vec::new();
        for name in s.split(',').map(str::trim) {
            let o: Objective = name.parse()?;
            if out.contains(&o) {
                return Err(format!("'{name}' is named twice in '{s}'"));
            }
            out.push(o);
        }
        if out.len() < 2 {
            return Err(format!("'{s}': name at least two objectives (of tov, tme, tem, grip, safe_time)"));
        }
        Ok(out)
    }
}

/// The weights of `objectives` (`None`: all 1): one per objective, non-negative, not all zero.
pub fn check_weights(objectives: &[Objective], weights: Option<&[f64]>) -> Result<Vec<f64>, String> {
    let names = objectives.iter().map(|o| o.name()).collect::<Vec<_>>().join(",");
    let w = weights.map_or_else(|| vec![1.0; objectives.len()], <[f64]>::to_vec);
    if w.len() != objectives.len() {
        return Err(format!(
            "--weights: {} objectives ({names}) need {} weights, got {} ({w:?})",
            objectives.len(),
            objectives.len(),
            w.len()
        ));
    }
    if w.iter().any(|x| !x.is_finite() || *x < 0.0) || w.iter().all(|x| *x == 0.0) {
        return Err(format!("--weights must be non-negative numbers, not all zero, got {w:?}"));
    }
    Ok(w)
}

impl std::str::FromStr for Objective {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Objective::ALL
            .into_iter()
            .find(|o| o.name() == s)
            .ok_or_else(|| format!("'{s}' is not an objective: tov, tme, tem, grip or safe_time"))
    }
}

/// One value per objective, indexed by [`Objective`] (NaN where a run has
/// none, as grip without a grip model). Stored as the array
/// `[tov, tme, tem, grip, safe_time]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Values([f64; Objective::ALL.len()]);

impl Values {
    /// The values `f` gives each objective.
    #[must_use]
    pub fn from_fn(f: impl Fn(Objective) -> f64) -> Values {
        Values(Objective::ALL.map(f))
    }

    /// Whether objective `o` has a value.
    #[must_use]
    pub fn has(&self, o: Objective) -> bool {
        !self[o].is_nan()
    }
}

impl std::ops::Index<Objective> for Values {
    type Output = f64;
    fn index(&self, o: Objective) -> &f64 {
        &self.0[o as usize]
    }
}

/// `v / max`, 0 when `max` is not positive: the paper's normalisation by the
/// largest value over a set of grasps.
#[must_use]
pub fn normalised(v: f64, max: f64) -> f64 {
    if max > 0.0 {
        v / max
    } else {
        0.0
    }
}

/// The largest of some values, 0 when none is positive (NaN ignored): what [`normalised`] divides by.
#[must_use]
pub fn largest(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0f64, f64::max)
}

/// Every key of `values` whose value is the best of objective `o` (several on
/// ties, in the order given; NaN takes no part).
#[must_use]
pub fn best<K: Copy>(o: Objective, values: impl IntoIterator<Item = (K, f64)>) -> Vec<K> {
    let vals: Vec<(K, f64)> = values.into_iter().filter(|(_, x)| !x.is_nan()).collect();
    let Some(top) = vals.iter().map(|&(_, x)| x).reduce(|a, b| if o.better(b, a) { b } else { a }) else {
        return Vec::new();
    };
    vals.into_iter().filter(|&(_, x)| x == top).map(|(k, _)| k).collect()
}

/// Best grasps and the conflict verdict for one task.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Selection {
    /// Grasp number with the largest H_TOV (None if no run succeeded).
    pub best_tov: Option<usize>,
    /// Grasp number with the smallest H_TME.
    pub best_tme: Option<usize>,
    /// Grasp number with the smallest H_TEM.
    pub best_tem: Option<usize>,
    /// True when the three best grasps are not all the same grasp.
    pub conflict: bool,
    /// Per grasp (same order as the input): the values divided by their maximum over the successful grasps.
    pub normalised: Vec<Option<Values>>,
    /// The verdict in words.
    pub verdict: String,
}

/// Normalise by the maximum over successful grasps and pick the best per
/// objective of the paper's three (max TOV, min TME, min TEM). `values[i]` is
/// `None` for a grasp whose run failed; it takes no part. Ties (equal values)
/// go to the lowest grasp number, so the choice is deterministic.
#[must_use]
pub fn select(grasp_numbers: &[usize], values: &[Option<Values>]) -> Selection {
    assert_eq!(grasp_numbers.len(), values.len());
    let max = Values::from_fn(|o| largest(values.iter().flatten().map(|v| v[o])));
    let normalised: Vec<Option<Values>> =
        values.iter().map(|v| v.map(|v| Values::from_fn(|o| normalised(v[o], max[o])))).collect();
    let best = |o: Objective| -> Option<usize> {
        let ok = grasp_numbers.iter().zip(values).filter_map(|(&g, v)| Some((g, v.as_ref()?[o])));
        best(o, ok).into_iter().min()
    };
    let (best_tov, best_tme, best_tem) = (best(Objective::Tov), best(Objective::Tme), best(Objective::Tem));
    let conflict = !(best_tov == best_tme && best_tme == best_tem);
    let evaluated = values.iter().filter(|v| v.is_some()).count();
    let verdict = match (best_tov, best_tme, best_tem) {
        (Some(a), Some(_), Some(_)) if evaluated == 1 => {
            format!("grasp {a} is the only grasp that could be evaluated: nothing to compare")
        }
        (Some(a), Some(_), Some(_)) if !conflict => {
            format!("grasp {a} is best in all three objectives (largest TOV, least effort, least effective mass): no conflict")
        }
        (Some(a), Some(b), Some(c)) => {
            format!("the objectives conflict: TOV favours grasp {a}, joint effort grasp {b}, effective mass grasp {c}")
        }
        _ => "no grasp could be evaluated".to_string(),
    };
    Selection { best_tov, best_tme, best_tem, conflict, normalised, verdict }
}
