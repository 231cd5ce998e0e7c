//! Multi-objective selection against brute force, an independent maximiser and
//! hand-made fronts, for three and four objectives.

use postgrasp::metrics::pareto::{
    analyse, dominates, ideal_nadir, knee, pareto_ranks, support_margin, supported, weighted_sum_choice, Point,
};
use proptest::prelude::*;

/// Ranks by peeling: rank r = points no remaining point dominates, after removing ranks < r. O(n³).
fn brute_ranks(points: &[Point]) -> Vec<usize> {
    let mut rank = vec![usize::MAX; points.len()];
    let mut r = 0;
    while rank.contains(&usize::MAX) {
        let layer: Vec<usize> = (0..points.len())
            .filter(|&i| {
                rank[i] == usize::MAX
                    && !(0..points.len()).any(|j| rank[j] == usize::MAX && dominates(&points[j], &points[i]))
            })
            .collect();
        for i in layer {
            rank[i] = r;
        }
        r += 1;
    }
    rank
}

/// Golden-section maximum of a concave function on [lo, hi].
fn max_concave(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..80 {
        if fa < fb {
            lo = a;
            a = b;
            fa = fb;
            b = lo + g * (hi - lo);
            fb = f(b);
        } else {
            hi = b;
            b = a;
            fb = fa;
            a = hi - g * (hi - lo);
            fa = f(a);
        }
    }
    f(lo).max(f(hi)).max(fa).max(fb)
}

/// The support margin for three objectives by nested golden-section search
/// over the weight simplex (the inner function is a minimum of linear
/// functions, so concave, and so is its partial maximum): an oracle
/// independent of the linear program.
fn golden_margin(front: &[Point], i: usize) -> f64 {
    let p = &front[i];
    let diffs: Vec<[f64; 3]> = front
        .iter()
        .enumerate()
        .filter(|(j, q)| *j != i && *q != p)
        .map(|(_, q)| [q[0] - p[0], q[1] - p[1], q[2] - p[2]])
        .collect();
    if diffs.is_empty() {
        return f64::INFINITY;
    }
    let f = |w1: f64, w2: f64| {
        let w3 = (1.0 - w1 - w2).max(0.0);
        diffs.iter().map(|d| d[0] * w1 + d[1] * w2 + d[2] * w3).fold(f64::INFINITY, f64::min)
    };
    max_concave(0.0, 1.0, |w1| max_concave(0.0, 1.0 - w1, |w2| f(w1, w2)))
}

/// The best weighted-sum margin over a grid of the k-simplex with `n` steps per axis (a lower bound of the LP's).
fn grid_margin(front: &[Point], i: usize, n: usize) -> f64 {
    let k = front[0].len();
    let mut best = f64::NEG_INFINITY;
    let mut w = vec![0usize; k];
    // Every composition of n into k parts.
    fn visit(front: &[Point], i: usize, n: usize, w: &mut Vec<usize>, at: usize, left: usize, best: &mut f64) {
        if at + 1 == w.len() {
            w[at] = left;
            let ws: Vec<f64> = w.iter().map(|&x| x as f64 / n as f64).collect();
            let p = &front[i];
            let m = front
                .iter()
                .enumerate()
                .filter(|(j, q)| *j != i && *q != p)
                .map(|(_, q)| q.iter().zip(p).zip(&ws).map(|((a, b), w)| (a - b) * w).sum::<f64>())
                .fold(f64::INFINITY, f64::min);
            *best = best.max(m);
            return;
        }
        for x in 0..=left {
            w[at] = x;
            visit(front, i, n, w, at + 1, left - x, best);
        }
    }
    visit(front, i, n, &mut w, 0, n, &mut best);
    best
}

fn point_sets() -> impl Strategy<Value = Vec<Point>> {
    // Coarse values make ties and duplicates common.
    prop::collection::vec(prop::array::uniform3(0u8..6).prop_map(|a| a.map(f64::from).to_vec()), 0..40)
}

fn front_of(points: &[Point]) -> Vec<Point> {
    let ranks = pareto_ranks(points);
    points.iter().zip(&ranks).filter(|(_, &r)| r == 0).map(|(p, _)| p.clone()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn non_dominated_sorting_equals_brute_force(points in point_sets()) {
        prop_assert_eq!(pareto_ranks(&points), brute_ranks(&points));
    }

    /// A weighted sum with positive weights always picks a front point that is supported.
    #[test]
    fn weighted_sums_pick_supported_front_points(points in prop::collection::vec(prop::array::uniform3(0.0..1.0f64).prop_map(|a| a.to_vec()), 1..30), w in prop::array::uniform3(0.01..1.0f64)) {
        let ranks = pareto_ranks(&points);
        let front = front_of(&points);
        let i = weighted_sum_choice(&front, &w).unwrap();
        prop_assert!(supported(&front, i), "margin {}", support_margin(&front, i));
        let j = weighted_sum_choice(&points, &w).unwrap();
        prop_assert_eq!(ranks[j], 0, "the weighted-sum choice over all points is on the front");
    }

    /// Three objectives: the linear program's margin equals the golden-section search's.
    #[test]
    fn lp_margin_equals_golden_section_for_three(points in prop::collection::vec(prop::array::uniform3(0.0..1.0f64).prop_map(|a| a.to_vec()), 2..20)) {
        let front = front_of(&points);
        for i in 0..front.len() {
            let (lp, gs) = (support_margin(&front, i), golden_margin(&front, i));
            prop_assert!(lp == gs || (lp - gs).abs() <= 1e-7, "point {i}: LP {lp} vs golden section {gs}");
        }
    }

    /// Four objectives: the LP's margin bounds every weight vector's (a 1/24 grid
    /// of the simplex) from above and is within the grid's resolution of the best.
    #[test]
    fn lp_margin_bounds_a_weight_grid_for_four(points in prop::collection::vec(prop::array::uniform4(0.0..1.0f64).prop_map(|a| a.to_vec()), 2..12)) {
        let front = front_of(&points);
        for i in 0..front.len() {
            let lp = support_margin(&front, i);
            if lp.is_infinite() { continue; }
            let grid = grid_margin(&front, i, 24);
            prop_assert!(grid <= lp + 1e-7, "point {i}: a grid weight beats the LP: {grid} > {lp}");
            prop_assert!(lp - grid <= 4.0 / 24.0, "point {i}: LP {lp} far above the grid's {grid}");
        }
    }
}

/// A known non-convex front: (0.7, 0.7, 0.7) is Pareto-optimal but lies behind the
/// plane through the three corners, so no weighted sum selects it; (0.5, 0.5, 0.5) does.
#[test]
fn non_convex_front() {
    let corners: Vec<Point> = vec![vec![0.0, 1.0, 1.0], vec![1.0, 0.0, 1.0], vec![1.0, 1.0, 0.0]];
    let mut points = corners.clone();
    points.push(vec![0.7, 0.7, 0.7]);
    assert_eq!(pareto_ranks(&points), vec![0, 0, 0, 0]);
    assert!(!supported(&points, 3));
    // The exact margin: max over w of min(1 − w_i) − 0.7 = 2/3 − 0.7.
    assert!((support_margin(&points, 3) - (2.0 / 3.0 - 0.7)).abs() < 1e-9);
    for c in 0..3 {
        assert!(supported(&points, c));
    }
    for w in [[1.0, 1.0, 1.0], [1.0, 0.2, 0.3], [0.1, 0.1, 5.0]] {
        assert_ne!(weighted_sum_choice(&points, &w), Some(3));
    }
    let mut convex = corners;
    convex.push(vec![0.5, 0.5, 0.5]);
    assert!(supported(&convex, 3));
    assert_eq!(weighted_sum_choice(&convex, &[1.0, 1.0, 1.0]), Some(3));
    // What the report shows: the corners selectable, (0.7, 0.7, 0.7) not, a dominated
    // point (1, 1, 1) neither (it is not on the front).
    points.push(vec![1.0, 1.0, 1.0]);
    let a = analyse(&points, &[1.0, 1.0, 1.0]);
    assert_eq!(a.front, vec![0, 1, 2, 3]);
    assert_eq!(a.selectable, vec![Some(true), Some(true), Some(true), Some(false), None]);
}

/// Four objectives, non-convex: the four unit-simplex corners `1 − e_i` and the
/// point (0.8, 0.8, 0.8, 0.8) behind their hyperplane (Σ = 3, it has 3.2). Its
/// margin is max_w min_i (1 − w_i) − 0.8 = 3/4 − 0.8 = −0.05; a brute-force
/// scan of 20 000 random weight vectors never selects it; the corners and the
/// point (0.7, 0.7, 0.7, 0.7) in front of the hyperplane are selected.
#[test]
fn non_convex_front_with_four_objectives() {
    let corners: Vec<Point> = (0..4).map(|i| (0..4).map(|j| if i == j { 0.0 } else { 1.0 }).collect()).collect();
    let mut points = corners.clone();
    points.push(vec![0.8; 4]);
    assert_eq!(pareto_ranks(&points), vec![0; 5]);
    assert!((support_margin(&points, 4) + 0.05).abs() < 1e-9, "{}", support_margin(&points, 4));
    assert!(!supported(&points, 4));
    for c in 0..4 {
        assert!(supported(&points, c));
    }
    // A deterministic scan of weights (a linear congruential sequence).
    let mut x: u64 = 12345;
    let mut next = || {
        x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..20_000 {
        let w: Vec<f64> = (0..4).map(|_| next()).collect();
        assert_ne!(weighted_sum_choice(&points, &w), Some(4), "weights {w:?}");
    }
    let mut convex = corners;
    convex.push(vec![0.7; 4]);
    assert!(supported(&convex, 4));
    assert_eq!(weighted_sum_choice(&convex, &[1.0; 4]), Some(4));
}

#[test]
fn ties_ideal_nadir_and_knee() {
    let points: Vec<Point> = [[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [2.0, 1.0, 3.0], [3.0, 3.0, 3.0], [1.5, 1.5, 2.0]]
        .iter()
        .map(|p| p.to_vec())
        .collect();
    let ranks = pareto_ranks(&points);
    assert_eq!(ranks, vec![0, 0, 0, 1, 0], "equal points share a rank");
    assert_eq!(weighted_sum_choice(&points[..2], &[1.0, 1.0, 1.0]), Some(0), "ties go to the lowest index");
    let (ideal, nadir) = ideal_nadir(&points, &ranks).unwrap();
    assert_eq!(ideal, [1.0, 1.0, 2.0]);
    assert_eq!(nadir, [2.0, 2.0, 3.0]);
    assert_eq!(knee(&points, &ranks), Some(4));
    // The knee first of the front: found there, not taken as the last one seen.
    let first: Vec<Point> = [4, 0, 2].iter().map(|&i| points[i].clone()).collect();
    assert_eq!(knee(&first, &pareto_ranks(&first)), Some(0));
    assert_eq!(pareto_ranks(&[]), Vec::<usize>::new());
    assert_eq!(knee(&[], &[]), None);
    // Costs far from zero: distances are from the ideal point (10, 10), range 3. By hand,
    // (10, 13) and (13, 10) are 1 away, (11.6, 11.6) 2·(1.6/3)² = 0.569: the knee. Measured
    // from the origin instead, (p + ideal)/range, the ends would win (103.2 against 103.7).
    let offset: Vec<Point> = [[10.0, 13.0], [11.6, 11.6], [13.0, 10.0]].iter().map(|p| p.to_vec()).collect();
    assert_eq!(knee(&offset, &pareto_ranks(&offset)), Some(1));
}

/// Points on a flat part of the front's convex hull are supported: a weighted
/// sum that ties them selects each (margin 0 up to the LP's rounding, which the
/// tolerance must admit on the negative side only).
#[test]
fn points_on_a_flat_part_of_the_hull_are_supported() {
    // The tolerance scales with the objectives: at 1e-3 a dent of 1e-9 is still a dent
    // (docs/checks.md: the mutant that divided by the scale instead).
    for scale in [1e-3, 1.0, 1e3] {
        let front: Vec<Point> = (0..5).map(|k| vec![scale * k as f64, scale * (4 - k) as f64]).collect();
        for i in 0..5 {
            assert!(supported(&front, i), "scale {scale}, point {i}: margin {}", support_margin(&front, i));
        }
        // Lifted off the segment by 1e-6 of the scale, the middle point is no longer selectable.
        let mut dented = front.clone();
        dented[2][1] += 1e-6 * scale;
        assert!(!supported(&dented, 2), "scale {scale}: margin {}", support_margin(&dented, 2));
    }
    // Collinear in exact arithmetic, not in binary (0.1 k, 0.7 - 1.3 · 0.1 k, and a
    // three-objective plane): the rounded margins fall either side of 0, and the points
    // on the flat part stay supported.
    let line: Vec<Point> = (0..6).map(|k| vec![0.1 * k as f64, 0.7 - 1.3 * (0.1 * k as f64)]).collect();
    let plane: Vec<Point> = (0..4)
        .flat_map(|a| (0..4 - a).map(move |b| (a, b)))
        .map(|(a, b)| {
            let (x, y) = (0.1 * a as f64, 0.3 * b as f64 / 3.0);
            vec![x, y, 0.9 - x - y]
        })
        .collect();
    for scale in [1e-3, 1.0, 1e6] {
        for front in [&line, &plane] {
            let front: Vec<Point> = front.iter().map(|p| p.iter().map(|x| x * scale).collect()).collect();
            for i in 0..front.len() {
                assert!(
                    supported(&front, i),
                    "x {scale}: {front:?}, point {i}: margin {:e}",
                    support_margin(&front, i)
                );
            }
        }
    }
}

/// The knee scales each objective to its ideal-nadir range before measuring:
/// on the front (0, 100), (0.5, 20), (1, 0) the scaled distances to the ideal
/// are 1, 0.29 and 1, so the middle point is the knee (unscaled, or scaled the
/// wrong way, the last point would be).
#[test]
fn the_knee_scales_objectives_to_their_ranges() {
    let points: Vec<Point> = vec![vec![0.0, 100.0], vec![0.5, 20.0], vec![1.0, 0.0]];
    assert_eq!(knee(&points, &pareto_ranks(&points)), Some(1));
    // An objective equal on the whole front has no range and is left out (scaled, it
    // would be 0/0): the middle point, 0.3² + 0.3² from the ideal, is the knee.
    let flat: Vec<Point> = vec![vec![0.0, 7.0, 1.0], vec![0.3, 7.0, 0.3], vec![1.0, 7.0, 0.0]];
    assert_eq!(knee(&flat, &pareto_ranks(&flat)), Some(1));
}

/// `--objectives` names at least two objectives, each once; `--weights` one
/// non-negative weight per objective, not all zero.
#[test]
fn objective_lists_and_weights_are_checked() {
    use postgrasp::metrics::objective::{check_weights, Objective};
    assert_eq!(Objective::parse_list("tov,tme"), Ok(vec![Objective::Tov, Objective::Tme]));
    assert!(Objective::parse_list("tov").unwrap_err().contains("at least two"));
    assert!(Objective::parse_list("tov,tov").unwrap_err().contains("twice"));
    let three = [Objective::Tov, Objective::Tme, Objective::Tem];
    assert_eq!(check_weights(&three, None), Ok(vec![1.0; 3]));
    assert_eq!(check_weights(&three, Some(&[0.0, 2.0, 1.0])), Ok(vec![0.0, 2.0, 1.0]));
    for bad in [[-1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [f64::NAN, 1.0, 1.0], [f64::INFINITY, 1.0, 1.0]] {
        assert!(check_weights(&three, Some(&bad)).is_err(), "{bad:?}");
    }
    assert!(check_weights(&three, Some(&[1.0, 1.0])).is_err());
}

/// `Objective::better` is strict, as its name says: no value is better than
/// itself, whether the objective is maximised (TOV) or minimised.
#[test]
fn a_value_is_not_better_than_itself() {
    use postgrasp::metrics::objective::Objective;
    for o in Objective::ALL {
        assert!(!o.better(1.0, 1.0), "{o:?}");
    }
    assert!(Objective::Tov.better(2.0, 1.0) && !Objective::Tov.better(1.0, 2.0));
    assert!(Objective::Tme.better(1.0, 2.0) && !Objective::Tme.better(2.0, 1.0));
}

/// Unequal weights: the weighted-sum cost is w·x (not x/w, not x + w), so
/// (1, 0) beats (0, 0.6) under weights (1, 2), 1 against 1.2, and loses
/// under (2, 1), 2 against 0.6.
#[test]
fn the_weighted_sum_weighs_each_cost() {
    let points: Vec<Point> = vec![vec![1.0, 0.0], vec![0.0, 0.6]];
    assert_eq!(weighted_sum_choice(&points, &[1.0, 2.0]), Some(0));
    assert_eq!(weighted_sum_choice(&points, &[2.0, 1.0]), Some(1));
}

/// Two candidates with the same values: the copy is not a rival of the point
/// it repeats. A margin is then that of the front without the copy, and a
/// point that nothing else differs from has +∞ (docs/checks.md: the mutant
/// that kept copies as rivals).
#[test]
fn a_repeated_point_is_not_its_own_rival() {
    let front: Vec<Point> = vec![vec![0.0, 1.0], vec![0.0, 1.0], vec![1.0, 0.0]];
    // max over the simplex of w·((1, 0) − (0, 1)) = w₁ − w₂: 1, at w = (1, 0).
    for i in [0, 1] {
        assert!((support_margin(&front, i) - 1.0).abs() < 1e-9, "point {i}: {}", support_margin(&front, i));
    }
    assert!((support_margin(&front, 2) - 1.0).abs() < 1e-9, "{}", support_margin(&front, 2));
    assert_eq!(support_margin(&[vec![2.0, 3.0], vec![2.0, 3.0]], 0), f64::INFINITY);
}
