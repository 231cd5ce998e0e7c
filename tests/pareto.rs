//! Multi-objective selection against brute force and hand-made fronts.

use postgrasp::metrics::pareto::{
    dominates, ideal_nadir, knee, pareto_ranks, support_margin, supported, weighted_sum_choice, Point,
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

fn point_sets() -> impl Strategy<Value = Vec<Point>> {
    // Coarse values make ties and duplicates common.
    prop::collection::vec(prop::array::uniform3(0u8..6).prop_map(|a| a.map(f64::from)), 0..40)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn non_dominated_sorting_equals_brute_force(points in point_sets()) {
        prop_assert_eq!(pareto_ranks(&points), brute_ranks(&points));
    }

    /// A weighted sum with positive weights always picks a front point that is supported.
    #[test]
    fn weighted_sums_pick_supported_front_points(points in prop::collection::vec(prop::array::uniform3(0.0..1.0f64), 1..30), w in prop::array::uniform3(0.01..1.0f64)) {
        let ranks = pareto_ranks(&points);
        let front: Vec<Point> = points.iter().zip(&ranks).filter(|(_, &r)| r == 0).map(|(p, _)| *p).collect();
        let i = weighted_sum_choice(&front, &w).unwrap();
        prop_assert!(supported(&front, i), "margin {}", support_margin(&front, i));
        let j = weighted_sum_choice(&points, &w).unwrap();
        prop_assert_eq!(ranks[j], 0, "the weighted-sum choice over all points is on the front");
    }
}

/// A known non-convex front: (0.7, 0.7, 0.7) is Pareto-optimal but lies behind the
/// plane through the three corners, so no weighted sum selects it; (0.5, 0.5, 0.5) does.
#[test]
fn non_convex_front() {
    let corners = [[0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]];
    let mut points: Vec<Point> = corners.to_vec();
    points.push([0.7, 0.7, 0.7]);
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
    let mut convex = corners.to_vec();
    convex.push([0.5, 0.5, 0.5]);
    assert!(supported(&convex, 3));
    assert_eq!(weighted_sum_choice(&convex, &[1.0, 1.0, 1.0]), Some(3));
}

#[test]
fn ties_ideal_nadir_and_knee() {
    let points = vec![[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [2.0, 1.0, 3.0], [3.0, 3.0, 3.0], [1.5, 1.5, 2.0]];
    let ranks = pareto_ranks(&points);
    assert_eq!(ranks, vec![0, 0, 0, 1, 0], "equal points share a rank");
    assert_eq!(weighted_sum_choice(&points[..2], &[1.0, 1.0, 1.0]), Some(0), "ties go to the lowest index");
    let (ideal, nadir) = ideal_nadir(&points, &ranks).unwrap();
    assert_eq!(ideal, [1.0, 1.0, 2.0]);
    assert_eq!(nadir, [2.0, 2.0, 3.0]);
    assert_eq!(knee(&points, &ranks), Some(4));
    assert_eq!(pareto_ranks(&[]), Vec::<usize>::new());
    assert_eq!(knee(&[], &[]), None);
}
