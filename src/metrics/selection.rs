//! Comparing grasps on one task: the paper's normalisation, the best grasp per
//! objective, and whether the objectives conflict.

use serde::Serialize;

/// Which scalar of a metric the comparison uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Norm {
    /// `∫ f ds` (the paper's equations).
    Integral,
    /// `sqrt(∫ f² ds)` (the paper's figure caption).
    L2,
}

/// An objective a grasp is compared on, by its name everywhere (`--objectives`,
/// reports, CSV columns).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, serde::Deserialize)]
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

/// Objective values of one grasp: `[H_TOV, H_TME, H_TEM]`.
pub type Objectives = [f64; 3];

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
    pub normalised: Vec<Option<Objectives>>,
    /// The verdict in words.
    pub verdict: String,
}

/// Normalise by the maximum over successful grasps and pick the best per
/// objective (max TOV, min TME, min TEM). `values[i]` is `None` for a grasp
/// whose run failed; it takes no part. Ties (equal values) go to the lowest
/// grasp number, so the choice is deterministic.
#[must_use]
pub fn select(grasp_numbers: &[usize], values: &[Option<Objectives>]) -> Selection {
    assert_eq!(grasp_numbers.len(), values.len());
    let mut max = [0.0f64; 3];
    for v in values.iter().flatten() {
        for k in 0..3 {
            max[k] = max[k].max(v[k]);
        }
    }
    let normalised: Vec<Option<Objectives>> = values
        .iter()
        .map(|v| v.map(|v| std::array::from_fn(|k| if max[k] > 0.0 { v[k] / max[k] } else { 0.0 })))
        .collect();
    let best = |k: usize, larger: bool| -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for (&g, v) in grasp_numbers.iter().zip(values) {
            let Some(v) = v else { continue };
            let better = match best {
                None => true,
                Some((bg, bv)) => {
                    if larger {
                        v[k] > bv || (v[k] == bv && g < bg)
                    } else {
                        v[k] < bv || (v[k] == bv && g < bg)
                    }
                }
            };
            if better {
                best = Some((g, v[k]));
            }
        }
        best.map(|(g, _)| g)
    };
    let (best_tov, best_tme, best_tem) = (best(0, true), best(1, false), best(2, false));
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
