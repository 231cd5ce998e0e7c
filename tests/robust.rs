//! Grasp choice under uncertainty (issue 15): the statistics against NumPy and
//! SciPy golden values, the Sobol design's stratification, `--vary` parsing and
//! application, the report's probabilities and choices against hand-computed
//! values on synthetic results, determinism over thread counts, shard-and-merge
//! equivalence for `robust`, `pareto` and `sweep`, merge's refusals, and the
//! paper-matched scene's agreement count.

mod common;

use common::{bin, repo};
use postgrasp::metrics::objective::{Objective, Values};
use postgrasp::metrics::stats::{cvar, kendall_tau_b, mean_std, quantile};
use postgrasp::pipeline::robust::{robust_report, units, Feasibility, Raw, StudyContext, Unit, UnitResult};
use postgrasp::planning::variation::{design, parse_vary, Spread, VaryKey};

fn golden() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(repo("tests/fixtures/stats_golden.json")).unwrap()).unwrap()
}

fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Quantiles (type 7), mean, standard deviation, Kendall's τ-b (ties) and CVaR
/// at 90 % equal NumPy's, SciPy's and an exact rational integration's.
#[test]
fn statistics_match_numpy_and_scipy() {
    let g = golden();
    for case in g["cases"].as_array().unwrap() {
        let (x, y) = (f64s(&case["x"]), f64s(&case["y"]));
        for (p, want) in case["quantiles"].as_object().unwrap() {
            let p: f64 = p.parse().unwrap();
            assert!((quantile(&x, p) - want.as_f64().unwrap()).abs() < 1e-12, "n {} q{p}", x.len());
        }
        let (mean, std) = mean_std(&x);
        assert!((mean - case["mean"].as_f64().unwrap()).abs() < 1e-12);
        match case["std"].as_f64() {
            Some(s) => assert!((std - s).abs() < 1e-12),
            None => assert!(std.is_nan()),
        }
        if let Some(t) = case.get("kendall_tau_b").and_then(serde_json::Value::as_f64) {
            assert!((kendall_tau_b(&x, &y) - t).abs() < 1e-12, "n {}: {} vs scipy {t}", x.len(), kendall_tau_b(&x, &y));
        }
        assert!((cvar(&x, 0.9) - case["cvar90"].as_f64().unwrap()).abs() < 1e-12, "n {}", x.len());
    }
    assert!(kendall_tau_b(&[1.0, 1.0], &[1.0, 2.0]).is_nan(), "a constant sample has no rank correlation");
    assert_eq!(kendall_tau_b(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]), -1.0);
}

/// Kendall's τ-b on samples with pairs tied in both at once equals SciPy's: such
/// a pair counts in both tie terms of the denominator (counting it in one only
/// shifts every case below by more than 1e-3).
#[test]
fn kendall_tau_b_with_joint_ties_matches_scipy() {
    let g = golden();
    let cases = g["joint_tie_cases"].as_array().unwrap();
    let with_joint_ties = cases.iter().filter(|c| c["pairs_tied_in_both"].as_u64().unwrap() > 0).count();
    assert!(with_joint_ties >= 4, "the golden cases must hold pairs tied in both");
    for case in cases {
        let (x, y) = (f64s(&case["x"]), f64s(&case["y"]));
        let want = case["kendall_tau_b"].as_f64().unwrap();
        let got = kendall_tau_b(&x, &y);
        assert!((got - want).abs() < 1e-12, "n {}: {got} vs scipy {want}", x.len());
    }
}

/// Every dimension of a 2^k-point scrambled Sobol design has one point in each
/// of the 2^k equal intervals; the same seed gives the same points, another
/// seed others.
#[test]
fn the_sobol_design_is_stratified_and_seeded() {
    let n = 256;
    let d = design(n, 9, 7);
    for k in 0..9 {
        let mut bins = vec![0; n];
        for p in &d {
            bins[(p[k] * n as f64) as usize] += 1;
        }
        assert!(bins.iter().all(|&b| b == 1), "dimension {k}");
    }
    assert_eq!(d, design(n, 9, 7));
    assert_ne!(d, design(n, 9, 8));
}

#[test]
fn vary_entries_are_checked() {
    let v = parse_vary("object.yaw_deg={0|180},object.position=0.02,gravity={on|off}").unwrap();
    assert_eq!(
        v.iter().map(|x| x.key).collect::<Vec<_>>(),
        [VaryKey::ObjectPosition, VaryKey::ObjectYawDeg, VaryKey::Gravity]
    );
    assert_eq!(v[1].spread, Spread::Choice(vec!["0".into(), "180".into()]));
    for (bad, want) in [
        ("object.colour=1", "not a key of --vary"),
        ("object.mass=1.5", "below 1"),
        ("object.position=-0.1", "non-negative"),
        ("gravity=0.5", "is a choice"),
        ("gravity={on|sideways}", "neither on nor off"),
        ("task.time_law={minimum_jerk|quintic}", "not a time law"),
        ("object.position=0.01,object.position=0.02", "varied twice"),
        ("start={1|2}", "is a spread"),
        ("object.position", "expected KEY=SPREAD"),
    ] {
        let e = parse_vary(bad).unwrap_err();
        assert!(e.contains(want), "{bad}: {e}");
    }
}

/// A yaw of 180° turns the object about the vertical through its CoM: grasp 1
/// then stands where grasp 10 stood (the grasps are symmetric about the CoM).
#[test]
fn a_half_turn_swaps_the_ends() {
    let setup = common::paper_setup(None);
    let v = parse_vary("object.yaw_deg={180}").unwrap();
    let u = units(&v, setup.chain.nv(), 0, 1);
    let Unit::OneAtATime { variant, .. } = &u[1] else { panic!("{u:?}") };
    let (turned, _) = setup.varied(variant, &[]);
    let at = |s: &postgrasp::pipeline::Setup, g: usize| {
        (s.scene.object.base_from_object * s.scene.grasps[g].object_from_grasp).translation.vector
    };
    assert!((at(&turned, 0) - at(&setup, 9)).norm() < 1e-12);
    assert!((at(&turned, 9) - at(&setup, 0)).norm() < 1e-12);
}

fn raw(v: Option<[f64; 3]>) -> Raw {
    Raw {
        status: if v.is_some() { "ok".into() } else { "ik_failed".into() },
        values: v.map(|v| {
            Values::from_fn(|o| match o {
                Objective::Tov => v[0],
                Objective::Tme => v[1],
                Objective::Tem => v[2],
                Objective::Grip => f64::NAN,
                Objective::SafeTime => 1.0,
            })
        }),
    }
}

/// Three grasps, a nominal unit and four samples with hand-computed answers:
/// ties split p_best, an infeasible grasp costs 1, a sample without a feasible
/// grasp is counted apart.
#[test]
fn report_probabilities_and_choices_by_hand() {
    let grasps: Vec<(usize, String)> = (1..=3).map(|g| (g, format!("g{g}"))).collect();
    let vary = parse_vary("object.mass=0.1").unwrap();
    let mut us = vec![Unit::Nominal];
    us.extend((0..4).map(|index| Unit::Sample { index, variant: Default::default() }));
    // [TOV, TME, TEM]: TOV maximised.
    let units_raw = [
        [Some([1.0, 2.0, 3.0]), Some([2.0, 2.0, 2.0]), Some([3.0, 1.0, 4.0])], // nominal
        [Some([1.0, 1.0, 1.0]), Some([2.0, 2.0, 2.0]), Some([2.0, 3.0, 3.0])], // TOV tie 2 and 3
        [Some([4.0, 1.0, 1.0]), None, Some([2.0, 2.0, 2.0])],                  // grasp 2 infeasible
        [None, None, None],                                                    // nothing feasible
        [Some([1.0, 2.0, 2.0]), Some([2.0, 2.0, 1.0]), Some([3.0, 2.0, 2.0])], // TME tie all three
    ];
    let results: Vec<UnitResult> = units_raw
        .iter()
        .enumerate()
        .map(|(index, u)| UnitResult { index, outcomes: vec![u.iter().map(|v| raw(*v)).collect()] })
        .collect();
    let objectives = Objective::PAPER;
    let ctx = StudyContext {
        task: 0,
        task_name: "t",
        grasps: &grasps,
        vary: &vary,
        vary_text: "object.mass=0.1",
        units: &us,
        samples: 4,
        seed: 1,
        grasp_set: "scene",
        feasibility: Feasibility::Pipeline,
        objectives: &objectives,
        weights: &[1.0, 1.0, 1.0],
        grip: false,
    };
    let r = robust_report(&ctx, &results);
    assert_eq!(r.p_no_feasible, 0.25);
    let p = |g: usize, o: &str| r.grasps[g].p_best[o];
    // TOV best: sample 1 grasps 2 and 3 tie (½ each), sample 2 grasp 1, sample 4 grasp 3; over 3 usable samples.
    assert_eq!([p(0, "tov"), p(1, "tov"), p(2, "tov")], [1.0 / 3.0, 0.5 / 3.0, 1.5 / 3.0]);
    // TME best (least): sample 1 grasp 1, sample 2 grasp 1, sample 4 all three tie (⅓ each).
    let tme = [p(0, "tme"), p(1, "tme"), p(2, "tme")];
    for (a, b) in tme.iter().zip([(2.0 + 1.0 / 3.0) / 3.0, (1.0 / 3.0) / 3.0, (1.0 / 3.0) / 3.0]) {
        assert!((a - b).abs() < 1e-15);
    }
    for o in ["tov", "tme", "tem"] {
        let sum: f64 = (0..3).map(|g| p(g, o)).sum();
        assert!((sum - 1.0).abs() < 1e-12, "{o}: p_best sums to {sum}");
    }
    assert_eq!(r.grasps[1].p_infeasible, 0.5);
    assert_eq!(r.grasps[1].p_infeasible_by_status["ik_failed"], 0.5);
    // Sample 2, weighted costs (equal weights): TOV costs 1 − v/4, others v/max over feasible {1, 3}:
    // grasp 1 (0 + 0.5 + 0.5)/3 = 1/3, grasp 2 infeasible 1, grasp 3 (0.5 + 1 + 1)/3 = 5/6.
    // Sample 1: max (2, 3, 3): grasp 1 (0.5 + 1/3 + 1/3)/3 = 7/18, grasp 2 (0 + 2/3 + 2/3)/3 = 4/9, grasp 3 (0 + 1 + 1)/3 = 2/3.
    // Sample 4: max (3, 2, 2): grasp 1 (2/3 + 1 + 1)/3 = 8/9, grasp 2 (1/3 + 1 + 0.5)/3 = 11/18, grasp 3 (0 + 1 + 1)/3 = 2/3.
    let expected = [
        (7.0 / 18.0 + 1.0 / 3.0 + 8.0 / 9.0) / 3.0,
        (4.0 / 9.0 + 1.0 + 11.0 / 18.0) / 3.0,
        (2.0 / 3.0 + 5.0 / 6.0 + 2.0 / 3.0) / 3.0,
    ];
    for (g, e) in expected.iter().enumerate() {
        assert!(
            (r.grasps[g].expected_utility - (1.0 - e)).abs() < 1e-12,
            "grasp {}: {}",
            g + 1,
            r.grasps[g].expected_utility
        );
    }
    // CVaR90 of three samples is the largest weighted cost.
    assert!((r.grasps[0].cvar90_cost - 8.0 / 9.0).abs() < 1e-12);
    assert!((r.grasps[1].cvar90_cost - 1.0).abs() < 1e-12);
    assert_eq!(r.robust_choice_expected_utility, Some(1));
    assert_eq!(r.robust_choice_cvar90, Some(3));
    // Nominal weighted costs: max (3, 2, 4): g1 (2/3 + 1 + 0.75)/3, g2 (1/3 + 1 + 0.5)/3, g3 (0 + 0.5 + 1)/3: grasp 3.
    assert_eq!(r.nominal_choice, Some(3));
    // Pareto fronts: sample 1 {1, 2} (grasp 3's (0, 1, 1) is dominated by grasp 2's (0, 2/3, 2/3)),
    // sample 2 {1} (grasp 1 dominates grasp 3), sample 4 {2, 3} (grasp 2 dominates grasp 1).
    let front: Vec<f64> = r.grasps.iter().map(|g| g.p_front).collect();
    for (a, b) in front.iter().zip([2.0 / 3.0, 2.0 / 3.0, 1.0 / 3.0]) {
        assert!((a - b).abs() < 1e-12, "{front:?}");
    }
    // τ-b of TOV against nominal (1, 2, 3): sample 1 (1, 2, 2) → 2/√6; sample 2 (4, 3) over grasps 1, 3 → −1; sample 4 (1, 2, 3) → 1.
    let t = &r.rank_agreement["tov"];
    assert_eq!(t.samples, 3);
    assert!((t.mean - (2.0 / 6f64.sqrt() - 1.0 + 1.0) / 3.0).abs() < 1e-12, "{}", t.mean);
}

fn run_ok(args: &[&str], out: &std::path::Path, threads: &str) {
    let o = bin().env("RAYON_NUM_THREADS", threads).args(args).arg("--out").arg(out).arg("--quiet").output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

/// Every file of `a` equals the one of `b`, and `b` has no others.
fn same_tree(a: &std::path::Path, b: &std::path::Path) {
    let list = |d: &std::path::Path| -> Vec<std::path::PathBuf> {
        let mut out = Vec::new();
        let mut stack = vec![d.to_path_buf()];
        while let Some(p) = stack.pop() {
            for e in std::fs::read_dir(&p).unwrap() {
                let e = e.unwrap().path();
                if e.is_dir() {
                    stack.push(e);
                } else {
                    out.push(e.strip_prefix(d).unwrap().to_path_buf());
                }
            }
        }
        out.sort();
        out
    };
    let (la, lb) = (list(a), list(b));
    assert_eq!(la, lb, "the two outputs hold different files");
    assert!(!la.is_empty());
    for f in la {
        assert!(std::fs::read(a.join(&f)).unwrap() == std::fs::read(b.join(&f)).unwrap(), "{} differs", f.display());
    }
}

/// `robust` on 1 and 2 threads, and as 3 shards merged, writes byte-identical reports.
#[test]
fn robust_is_deterministic_and_shards_merge_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let args = ["robust", "--task", "tasks/task1.toml", "--task", "tasks/task3.toml", "--samples", "16", "--seed", "3"];
    let args: Vec<&str> =
        args.iter().copied().chain(["--vary", "object.position=0.02,object.yaw_deg={0|180},start=0.05"]).collect();
    run_ok(&args, &d.join("one"), "1");
    run_ok(&args, &d.join("two"), "2");
    same_tree(&d.join("one/report"), &d.join("two/report"));
    for k in 1..=3 {
        let mut a = args.clone();
        let s = format!("{k}/3");
        a.extend(["--shard", &s]);
        run_ok(&a, &d.join(format!("s{k}")), "2");
    }
    let o = bin()
        .args(["merge"])
        .args((1..=3).map(|k| d.join(format!("s{k}"))))
        .arg("--out")
        .arg(d.join("m"))
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same_tree(&d.join("one/report"), &d.join("m/report"));
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("one/report/robust_task1.json")).unwrap()).unwrap();
    assert_eq!(r["grasps"].as_array().unwrap().len(), 10);
    assert!(r["p_no_feasible"].as_f64().unwrap() < 1.0);
    for o in ["tov", "tme", "tem"] {
        let sum: f64 = r["grasps"].as_array().unwrap().iter().map(|g| g["p_best"][o].as_f64().unwrap()).sum();
        assert!((sum - 1.0).abs() < 1e-12, "{o}: p_best sums to {sum}");
    }
}

/// `pareto --grasps dense` and `sweep` as shards merge into the one-machine outputs, byte for byte.
#[test]
fn pareto_and_sweep_shards_merge_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let pareto = ["pareto", "--task", "tasks/task2.toml", "--grasps", "dense", "--integrator", "taylor"];
    let sweep = ["sweep", "--task", "tasks/task1.toml", "--grasps", "4,5,6"];
    for (name, args) in [("pareto", &pareto[..]), ("sweep", &sweep[..])] {
        run_ok(args, &d.join(format!("{name}_one")), "2");
        for k in 1..=2 {
            let mut a = args.to_vec();
            let s = format!("{k}/2");
            a.extend(["--shard", &s]);
            run_ok(&a, &d.join(format!("{name}_s{k}")), "2");
        }
        let o = bin()
            .arg("merge")
            .args((1..=2).map(|k| d.join(format!("{name}_s{k}"))))
            .arg("--out")
            .arg(d.join(format!("{name}_m")))
            .arg("--quiet")
            .output()
            .unwrap();
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        same_tree(&d.join(format!("{name}_one")), &d.join(format!("{name}_m")));
    }
}

/// merge refuses a missing shard, a shard given twice, shards of two commands,
/// and inputs changed since the shards ran (exit 2, naming the problem).
#[test]
fn merge_refuses_an_inconsistent_split() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = d.join("scene.toml");
    std::fs::copy(repo("scenes/paper.toml"), &scene).unwrap();
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("../urdf/baxter.urdf", &repo("urdf/baxter.urdf").display().to_string());
    std::fs::write(&scene, &text).unwrap();
    let sc = scene.display().to_string();
    let base = [
        "robust",
        "--scene",
        &sc,
        "--task",
        "tasks/task1.toml",
        "--grasps",
        "4,5",
        "--samples",
        "4",
        "--vary",
        "object.mass=0.1",
    ];
    for k in 1..=2 {
        let mut a = base.to_vec();
        let s = format!("{k}/2");
        a.extend(["--shard", &s]);
        run_ok(&a, &d.join(format!("s{k}")), "1");
    }
    run_ok(&["pareto", "--task", "tasks/task1.toml", "--grasps", "4,5", "--shard", "2/2"], &d.join("p"), "1");
    let merge = |dirs: &[&str]| {
        let o = bin().arg("merge").args(dirs.iter().map(|x| d.join(x))).arg("--out").arg(d.join("m")).output().unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).to_string())
    };
    let (code, err) = merge(&["s1"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("missing shards: 2/2"), "{err}");
    let (code, err) = merge(&["s1", "s1/shards/robust_1_of_2.bin", "s2"]);
    assert_eq!(code, Some(2), "a shard named twice: {err}");
    assert!(err.contains("is named twice"), "{err}");
    let (code, err) = merge(&["s1", "s2", "s2"]);
    assert_eq!(code, Some(2), "a folder named twice: {err}");
    assert!(err.contains("is named twice"), "{err}");
    std::fs::copy(d.join("s1/shards/robust_1_of_2.bin"), d.join("s2/shards/robust_1_of_2.bin")).unwrap();
    let (code, err) = merge(&["s1", "s2"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("shard 1/2 is given twice"), "{err}");
    std::fs::remove_file(d.join("s2/shards/robust_1_of_2.bin")).unwrap();
    let (code, err) = merge(&["s1", "p"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("pareto"), "{err}");
    std::fs::write(&scene, text.replace("mass = 0.4 ", "mass = 0.5 ")).unwrap();
    let (code, err) = merge(&["s1", "s2"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("scene.toml has changed"), "{err}");
    let o = bin().args(["robust", "--vary", "object.mass=0.1", "--shard", "0/4"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("K counts from 1"));
}

/// `scenes/paper_matched.toml` with `tasks/paper_matched/` reproduces the number
/// of the paper's claims its study found for it (7 of 9: docs/paper_study.md),
/// with the reference integrator.
#[test]
fn the_paper_matched_scene_agrees_with_seven_claims() {
    let scene = postgrasp::planning::Scene::from_file(&repo("scenes/paper_matched.toml")).unwrap();
    let setup = postgrasp::pipeline::Setup::new(scene, None).unwrap();
    assert!(!setup.gravity());
    let tasks: Vec<_> = (1..=3)
        .map(|i| postgrasp::planning::Task::from_file(&repo(&format!("tasks/paper_matched/task{i}.toml"))).unwrap())
        .collect();
    let claims = [
        (0, "tov", 1),
        (0, "tme", 1),
        (0, "tem", 1),
        (1, "tov", 6),
        (1, "tme", 1),
        (1, "tem", 1),
        (2, "tov", 1),
        (2, "tme", 2),
        (2, "tem", 1),
    ];
    let grasps = setup.scene.grasps.clone();
    let inputs = postgrasp::pipeline::Inputs::new(setup, tasks, grasps, "scene".into(), Default::default());
    let outcomes =
        postgrasp::pipeline::evaluate_all(&inputs, postgrasp::metrics::objective::Norm::Integral, &|_, _| Ok(()))
            .unwrap();
    let holds = claims
        .iter()
        .filter(|(t, o, g)| {
            let s = &outcomes[*t].selection;
            let best = match *o {
                "tov" => s.best_tov,
                "tme" => s.best_tme,
                _ => s.best_tem,
            };
            best == Some(*g)
        })
        .count();
    assert_eq!(holds, 7);
    // The nominal scene (gravity on) agrees with two.
    let nominal = postgrasp::pipeline::Inputs::new(
        common::paper_setup(None),
        common::paper_tasks(),
        inputs.grasps.clone(),
        "scene".into(),
        Default::default(),
    );
    let outcomes =
        postgrasp::pipeline::evaluate_all(&nominal, postgrasp::metrics::objective::Norm::Integral, &|_, _| Ok(()))
            .unwrap();
    let holds = claims
        .iter()
        .filter(|(t, o, g)| {
            let s = &outcomes[*t].selection;
            Some(*g)
                == match *o {
                    "tov" => s.best_tov,
                    "tme" => s.best_tme,
                    _ => s.best_tem,
                }
        })
        .count();
    assert_eq!(holds, 2);
}

/// The sample standard deviation by two passes stays accurate where
/// `Σ(x − mean)(x + mean)` (equal in exact arithmetic) loses everything to the
/// rounding of the mean: 1e8 + {0.3, 0.7, 0.8, 1.9} against Python's
/// `statistics.stdev` (exact rational arithmetic), 0.6849574231907045.
#[test]
fn the_standard_deviation_survives_a_large_mean() {
    let (mean, std) = mean_std(&[1e8 + 0.3, 1e8 + 0.7, 1e8 + 0.8, 1e8 + 1.9]);
    assert!((mean - 100_000_000.925).abs() < 1e-7, "{mean}");
    assert!((std / 0.684_957_423_190_704_5 - 1.0).abs() < 1e-12, "{std}");
}

/// CVaR over its whole range, by the definition's integral done by hand on
/// {4, 1, 3, 2}: at α = 0 the mean; at α = 0.6 the step quantile function is 3
/// on (0.6, 0.75] and 4 on (0.75, 1], so (3·0.15 + 4·0.25)/0.4 = 3.625; at α = 1
/// (its limit, reached by the clamp below 1) the largest sample; outside [0, 1]
/// clamped to the ends. The golden values hold α = 0.9 only.
#[test]
fn cvar_over_its_range_by_hand() {
    let x = [4.0, 1.0, 3.0, 2.0];
    for (alpha, want) in [(0.0, 2.5), (-0.5, 2.5), (0.6, 3.625), (0.75, 4.0), (1.0, 4.0), (1.5, 4.0)] {
        let got = cvar(&x, alpha);
        assert!((got - want).abs() < 1e-9, "α = {alpha}: {got}, by hand {want}");
    }
}
