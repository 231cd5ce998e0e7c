//! Multi-objective grasp selection over any number k ≥ 1 of objectives, all
//! **minimised** (pass e.g. `(1 − H_TOV/max, H_TME/max, H_TEM/max)`). Every
//! point of a set has the same k.
//!
//! - [`pareto_ranks`]: non-dominated sorting (Deb et al. 2002): rank 0 is the
//!   Pareto front, rank 1 the front of the rest, and so on. `a` dominates `b`
//!   when it is no worse in every objective and better in one; equal points do
//!   not dominate each other and share a rank.
//! - [`weighted_sum_choice`]: the point minimising `w·x` (ties to the lowest index).
//! - [`support_margin`], [`supported`]: whether some weighted sum with
//!   non-negative weights selects a front point, i.e.
//!   `max_{w ∈ simplex} min_q w·(q − p) ≥ 0` over the other front points q, a
//!   linear program in (w, t): maximise t subject to `w·(q − p) ≥ t` for every
//!   q, `Σ w = 1`, `w ≥ 0` (solved by `microlp`). Points failing it lie in a
//!   non-convex part of the front: no weighted sum picks them, whatever the weights.
//! - [`ideal_nadir`], [`knee`]: the front's best and worst value per objective, and
//!   the front point closest to the ideal after scaling each objective to the
//!   ideal-nadir range (the compromise or knee solution).

use microlp::{ComparisonOp, OptimizationDirection, Problem};

/// Objective vector, minimised.
pub type Point = Vec<f64>;

/// `a` dominates `b`: no worse everywhere, strictly better somewhere.
#[must_use]
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// Rank of every point (0 = Pareto front). O(n²) comparisons.
#[must_use]
pub fn pareto_ranks(points: &[Point]) -> Vec<usize> {
    let n = points.len();
    let mut dominated_by = vec![0usize; n];
    let mut dominates_list: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in 0..n {
            if i != j && dominates(&points[i], &points[j]) {
                dominates_list[i].push(j);
                dominated_by[j] += 1;
            }
        }
    }
    let mut rank = vec![usize::MAX; n];
    let mut current: Vec<usize> = (0..n).filter(|&i| dominated_by[i] == 0).collect();
    // Each pass ranks at least one point (dominance is acyclic), so n passes suffice.
    for r in 0..n {
        if current.is_empty() {
            break;
        }
        let mut next = Vec::new();
        for &i in &current {
            rank[i] = r;
            for &j in &dominates_list[i] {
                dominated_by[j] -= 1;
                if dominated_by[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        current = next;
    }
    rank
}

/// Index minimising `weights · x` (ties to the lowest index); `None` for no points.
#[must_use]
pub fn weighted_sum_choice(points: &[Point], weights: &[f64]) -> Option<usize> {
    let cost = |p: &Point| p.iter().zip(weights).map(|(x, w)| x * w).sum::<f64>();
    (0..points.len()).fold(None, |best: Option<usize>, i| match best {
        Some(b) if cost(&points[b]) <= cost(&points[i]) => Some(b),
        _ => Some(i),
    })
}

/// `max_{w ∈ simplex} min_{q ≠ p} w·(q − p)` for point `i` among `front`, by a
/// linear program; +∞ when no other point differs from it, NaN if the solver fails.
#[must_use]
pub fn support_margin(front: &[Point], i: usize) -> f64 {
    let p = &front[i];
    let k = p.len();
    let diffs: Vec<Vec<f64>> = front
        .iter()
        .enumerate()
        .filter(|(j, q)| *j != i && *q != p)
        .map(|(_, q)| q.iter().zip(p).map(|(a, b)| a - b).collect())
        .collect();
    if diffs.is_empty() {
        return f64::INFINITY;
    }
    let mut lp = Problem::new(OptimizationDirection::Maximize);
    let t = lp.add_var(1.0, (f64::NEG_INFINITY, f64::INFINITY));
    let w: Vec<_> = (0..k).map(|_| lp.add_var(0.0, (0.0, f64::INFINITY))).collect();
    lp.add_constraint(w.iter().map(|&v| (v, 1.0)).collect::<Vec<_>>(), ComparisonOp::Eq, 1.0);
    for d in &diffs {
        let mut row: Vec<_> = w.iter().zip(d).map(|(&v, &x)| (v, x)).collect();
        row.push((t, -1.0));
        lp.add_constraint(row, ComparisonOp::Ge, 0.0);
    }
    lp.solve().ok().and_then(|o| o.into_solution().ok()).map_or(f64::NAN, |s| s.objective())
}

/// The margin below which a front point counts as unsupported: −1e-9 times
/// the largest objective magnitude on the front (points on a flat part of the
/// convex hull count as supported; the LP solves to 1e-7 feasibility, far
/// tighter on problems this small and well scaled).
#[must_use]
pub fn support_tolerance(front: &[Point]) -> f64 {
    -1e-9 * front.iter().flat_map(|p| p.iter()).fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300)
}

/// Whether a weighted sum with non-negative weights can select front point `i`
/// (its [`support_margin`] is at least [`support_tolerance`]).
#[must_use]
pub fn supported(front: &[Point], i: usize) -> bool {
    support_margin(front, i) >= support_tolerance(front)
}

/// Everything [`analyse`] finds about a set of objective vectors.
#[derive(Clone, Debug, PartialEq)]
pub struct FrontAnalysis {
    /// Pareto rank of every point (0 = the front).
    pub ranks: Vec<usize>,
    /// Indices of the front's points, in input order.
    pub front: Vec<usize>,
    /// Per point: its [`support_margin`] among the front (front points only).
    pub margins: Vec<Option<f64>>,
    /// Per point: whether some weighted sum selects it (front points only).
    pub selectable: Vec<Option<bool>>,
    /// The point minimising the weighted sum.
    pub choice: Option<usize>,
    /// The [`knee`] of the front.
    pub knee: Option<usize>,
    /// The front's ideal and nadir points.
    pub ideal_nadir: Option<(Point, Point)>,
}

/// Ranks, the front, each front point's support margin and selectability, the
/// weighted-sum choice for `weights` (one per objective), the knee, ideal and nadir.
#[must_use]
pub fn analyse(points: &[Point], weights: &[f64]) -> FrontAnalysis {
    let ranks = pareto_ranks(points);
    let front: Vec<usize> = (0..points.len()).filter(|&k| ranks[k] == 0).collect();
    let front_points: Vec<Point> = front.iter().map(|&k| points[k].clone()).collect();
    let tolerance = support_tolerance(&front_points);
    let mut margins = vec![None; points.len()];
    let mut selectable = vec![None; points.len()];
    for (fi, &k) in front.iter().enumerate() {
        let m = support_margin(&front_points, fi);
        margins[k] = Some(m);
        selectable[k] = Some(m >= tolerance);
    }
    FrontAnalysis {
        choice: weighted_sum_choice(points, weights),
        knee: knee(points, &ranks),
        ideal_nadir: ideal_nadir(points, &ranks),
        ranks,
        front,
        margins,
        selectable,
    }
}

/// Best and worst value per objective over the points of rank 0.
#[must_use]
pub fn ideal_nadir(points: &[Point], ranks: &[usize]) -> Option<(Point, Point)> {
    let front: Vec<&Point> = points.iter().zip(ranks).filter(|(_, &r)| r == 0).map(|(p, _)| p).collect();
    let k = front.first()?.len();
    let mut ideal = vec![f64::INFINITY; k];
    let mut nadir = vec![f64::NEG_INFINITY; k];
    for p in front {
        for j in 0..k {
            ideal[j] = ideal[j].min(p[j]);
            nadir[j] = nadir[j].max(p[j]);
        }
    }
    Some((ideal, nadir))
}

/// The front point closest to the ideal point with every objective scaled to
/// its ideal-nadir range (objectives that do not vary on the front are ignored).
#[must_use]
pub fn knee(points: &[Point], ranks: &[usize]) -> Option<usize> {
    let (ideal, nadir) = ideal_nadir(points, ranks)?;
    let dist = |p: &Point| -> f64 {
        (0..ideal.len())
            .filter(|&k| nadir[k] > ideal[k])
            .map(|k| ((p[k] - ideal[k]) / (nadir[k] - ideal[k])).powi(2))
            .sum::<f64>()
    };
    (0..points.len()).filter(|&i| ranks[i] == 0).fold(None, |best: Option<usize>, i| match best {
        Some(b) if dist(&points[b]) <= dist(&points[i]) => Some(b),
        _ => Some(i),
    })
}
