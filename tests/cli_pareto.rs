//! `postgrasp pareto` through the real binary.

mod common;

use common::bin;
use serde_json::Value;

/// The paper's 10 grasps through `pareto` have the metrics `evaluate` reports, and the
/// front and weighted-sum choice follow from the written costs (recomputed here by brute force).
#[test]
fn pareto_on_the_paper_grasps() {
    let dir = tempfile::tempdir().unwrap();
    let (p, e) = (dir.path().join("p"), dir.path().join("e"));
    let o =
        bin().args(["pareto", "--task", "tasks/task2.toml", "--weights", "1,2,0.5", "--out"]).arg(&p).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("Pareto front: grasps"));
    let o = bin().args(["evaluate", "--task", "tasks/task2.toml", "--quiet", "--out"]).arg(&e).output().unwrap();
    assert!(o.status.success());
    let par: Value =
        serde_json::from_str(&std::fs::read_to_string(p.join("report/pareto_task2.json")).unwrap()).unwrap();
    let ev: Value = serde_json::from_str(&std::fs::read_to_string(e.join("report/summary.json")).unwrap()).unwrap();
    let cands = par["candidates"].as_array().unwrap();
    assert_eq!(cands.len(), 10);
    for (c, r) in cands.iter().zip(ev["runs"].as_array().unwrap()) {
        assert_eq!(c["grasp"], r["grasp"]);
        for k in ["h_tov", "h_tme", "h_tem"] {
            assert_eq!(c[k], r["metrics"][k], "grasp {} {k}", c["grasp"]);
        }
    }
    let cost: Vec<[f64; 3]> = cands.iter().map(|c| std::array::from_fn(|k| c["cost"][k].as_f64().unwrap())).collect();
    let dominated = |i: usize| {
        (0..cost.len()).any(|j| (0..3).all(|k| cost[j][k] <= cost[i][k]) && (0..3).any(|k| cost[j][k] < cost[i][k]))
    };
    let front: Vec<u64> =
        (0..cost.len()).filter(|&i| !dominated(i)).map(|i| cands[i]["grasp"].as_u64().unwrap()).collect();
    let listed: Vec<u64> = par["front"].as_array().unwrap().iter().map(|g| g.as_u64().unwrap()).collect();
    assert_eq!(listed, front);
    let w = [1.0, 2.0, 0.5];
    let best = (0..cost.len()).min_by(|&a, &b| {
        let f = |i: usize| (0..3).map(|k| w[k] * cost[i][k]).sum::<f64>();
        f(a).total_cmp(&f(b))
    });
    assert_eq!(par["weighted_sum_choice"].as_u64(), best.map(|i| cands[i]["grasp"].as_u64().unwrap()));
    for f in ["pareto_task2.csv", "pareto_task2_projections.png", "pareto_task2_parallel.svg"] {
        assert!(p.join("report").join(f).exists(), "{f}");
    }
}

#[test]
fn pareto_bad_weights_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    for w in ["0,0,0", "1,-1,1", "1,2"] {
        let o = bin()
            .args(["pareto", "--task", "tasks/task1.toml", "--weights", w, "--out"])
            .arg(dir.path())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{w}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
    }
}
