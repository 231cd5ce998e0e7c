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
    let table = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(table.contains("Pareto front: grasps"));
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
    // Grasp 10 needs 50.006 N·m on s1 (limit 50) while lifting: the one infeasible candidate.
    let infeasible: Vec<u64> =
        cands.iter().filter(|c| c["feasible"] == false).map(|c| c["grasp"].as_u64().unwrap()).collect();
    assert_eq!(infeasible, [10]);
    assert_eq!(cands[9]["status"], "torque_limit");
    assert!(cands[9]["cost"].is_null() && cands[9]["rank"].is_null());
    let cands: Vec<&Value> = cands.iter().filter(|c| c["feasible"] == true).collect();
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
    for f in
        ["pareto_task2.csv", "pareto_task2_projections.png", "pareto_task2_parallel.svg", "pareto_task2_grasps.svg"]
    {
        assert!(p.join("report").join(f).exists(), "{f}");
    }
    // The printed table and the figures name each minimised cost as docs/selection.md does.
    let svg = std::fs::read_to_string(p.join("report/pareto_task2_parallel.svg")).unwrap();
    for label in ["1 − H_TOV/max", "H_TME/max", "H_TEM/max"] {
        assert!(table.contains(label) && svg.contains(label), "{label} missing");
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

/// `--objectives` and `--weights` go together: each bad pairing exits 2 with a
/// message naming what is wrong; the grip objective needs the scene's grip
/// model; four objectives write a cost column each.
#[test]
fn pareto_objectives_and_their_weights() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["--objectives", "tov"], "at least two objectives"),
        (&["--objectives", "tov,speed"], "'speed' is not an objective"),
        (&["--objectives", "tov,tme,tov"], "named twice"),
        (&["--objectives", "tov,tme", "--weights", "1,1,1"], "2 objectives (tov,tme) need 2 weights, got 3"),
        (&["--objectives", "tov,grip"], "the grip objective needs [gripper] force and friction"),
        (
            &["--scene", "scenes/paper_friction.toml", "--objectives", "tov,tme,tem,grip", "--weights", "1,1,1"],
            "need 4 weights",
        ),
    ];
    for (args, want) in cases {
        let o = bin()
            .args(["pareto", "--task", "tasks/task1.toml"])
            .args(args)
            .arg("--out")
            .arg(dir.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    let o = bin()
        .args(["pareto", "--task", "tasks/task1.toml", "--scene", "scenes/paper_friction.toml", "--quiet"])
        .args(["--objectives", "grip,tov,tme,tem", "--weights", "2,1,1,1", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.path().join("report/pareto_task1.csv")).unwrap();
    let head = csv.lines().next().unwrap();
    assert!(head.contains("cost_grip,cost_tov,cost_tme,cost_tem,rank"), "{head}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report/pareto_task1.json")).unwrap()).unwrap();
    assert_eq!(json["objectives"], serde_json::json!(["grip", "tov", "tme", "tem"]));
    // The grip cost is the grip load (1 / margin) over its maximum among the feasible candidates.
    let rows: Vec<&serde_json::Value> =
        json["candidates"].as_array().unwrap().iter().filter(|c| c["feasible"] == true).collect();
    let load: Vec<f64> = rows.iter().map(|c| 1.0 / c["grip_margin"].as_f64().unwrap()).collect();
    let max = load.iter().copied().fold(0.0, f64::max);
    for (c, l) in rows.iter().zip(&load) {
        assert!((c["cost"][0].as_f64().unwrap() - l / max).abs() < 1e-12);
    }
}

/// The dense set through the binary with the screening integrator: the counts add
/// up, every rejected candidate carries a reason, every feasible one fits the
/// gripper, and the listed front is the brute-force non-dominated set of the
/// feasible candidates' costs.
#[test]
fn pareto_on_the_dense_set() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin()
        .args(["pareto", "--task", "tasks/task3.toml", "--grasps", "dense", "--integrator", "taylor", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let par: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report/pareto_task3.json")).unwrap()).unwrap();
    assert_eq!(par["integrator"], "taylor");
    let cands = par["candidates"].as_array().unwrap();
    assert_eq!(cands.len() as u64, par["candidate_count"].as_u64().unwrap());
    let rejected: u64 = par["rejected_by"].as_object().unwrap().values().map(|v| v.as_u64().unwrap()).sum();
    let feasible: Vec<&Value> = cands.iter().filter(|c| c["feasible"] == true).collect();
    assert_eq!(feasible.len() as u64 + rejected, cands.len() as u64);
    assert!(feasible.len() >= 50, "only {} feasible", feasible.len());
    for c in cands {
        if c["feasible"] == true {
            let w = c["closing_width"].as_f64().unwrap();
            assert!((0.016..=0.16).contains(&w), "grasp {}: width {w}", c["grasp"]);
            assert!(c["reason"].is_null());
        } else {
            assert!(c["reason"].as_str().is_some_and(|r| r.starts_with(c["status"].as_str().unwrap())), "{c}");
        }
    }
    let cost: Vec<[f64; 3]> =
        feasible.iter().map(|c| std::array::from_fn(|k| c["cost"][k].as_f64().unwrap())).collect();
    let dominated = |i: usize| {
        (0..cost.len()).any(|j| (0..3).all(|k| cost[j][k] <= cost[i][k]) && (0..3).any(|k| cost[j][k] < cost[i][k]))
    };
    let front: Vec<u64> =
        (0..cost.len()).filter(|&i| !dominated(i)).map(|i| feasible[i]["grasp"].as_u64().unwrap()).collect();
    let listed: Vec<u64> = par["front"].as_array().unwrap().iter().map(|g| g.as_u64().unwrap()).collect();
    assert_eq!(listed, front);
}

/// The dense set's report and figures are byte-identical on 1 and 2 threads.
#[test]
fn pareto_outputs_do_not_depend_on_threads() {
    let dir = tempfile::tempdir().unwrap();
    let mut outs = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(threads);
        let o = bin()
            .env("RAYON_NUM_THREADS", threads)
            .args(["pareto", "--task", "tasks/task1.toml", "--grasps", "dense", "--integrator", "taylor", "--quiet"])
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outs.push(out.join("report"));
    }
    for f in ["pareto_task1.json", "pareto_task1.csv", "pareto_task1_grasps.svg", "pareto_task1_projections.png"] {
        assert_eq!(std::fs::read(outs[0].join(f)).unwrap(), std::fs::read(outs[1].join(f)).unwrap(), "{f}");
    }
}

/// A run is never `ok` in one command and rejected in another without a word:
/// every paper grasp that `pareto` rejects at a torque or a velocity limit is
/// marked in `evaluate`'s table with pareto's own reason, and no other row is
/// (task 1, and task 1 at six times its speed, where the velocities go first).
#[test]
fn evaluate_marks_the_runs_pareto_rejects_at_a_joint_limit() {
    let dir = tempfile::tempdir().unwrap();
    // Task 1 at six times the speed: the wrist's velocity limits go first.
    let fast = dir.path().join("fast.toml");
    let text = std::fs::read_to_string(common::repo("tasks/task1.toml")).unwrap();
    let text = text.replace("duration = 1.5", "duration = 0.25").replace("duration = 3.0", "duration = 0.5");
    std::fs::write(&fast, text.replace("description = \"", "description = \"fast: ")).unwrap();
    let mut counts = Vec::new();
    for (task, name) in [(common::repo("tasks/task1.toml"), "task1"), (fast, "fast")] {
        let out = dir.path().join(name);
        let p =
            bin().args(["pareto", "--quiet", "--task"]).arg(&task).arg("--out").arg(out.join("p")).output().unwrap();
        assert!(p.status.success(), "{}", String::from_utf8_lossy(&p.stderr));
        let e = bin().args(["evaluate", "--task"]).arg(&task).arg("--out").arg(out.join("e")).output().unwrap();
        assert!(e.status.success(), "{}", String::from_utf8_lossy(&e.stderr));
        let table = String::from_utf8(e.stdout).unwrap();
        let json = std::fs::read_to_string(
            out.join(format!("p/report/pareto_{}.json", if name == "fast" { "fast" } else { "task1" })),
        );
        let report: Value = serde_json::from_str(&json.unwrap()).unwrap();
        let (mut torque, mut velocity) = (0, 0);
        for c in report["candidates"].as_array().unwrap() {
            let g = c["grasp"].as_u64().unwrap();
            let row = table.lines().find(|l| l.split_whitespace().next() == Some(&g.to_string())).unwrap();
            let status = c["status"].as_str().unwrap();
            if status == "torque_limit" || status == "velocity_limit" {
                let reason = c["reason"].as_str().unwrap();
                assert!(row.ends_with(&format!("ok, {reason}")), "{name} grasp {g}: '{row}' lacks '{reason}'");
                *(if status == "torque_limit" { &mut torque } else { &mut velocity }) += 1;
            } else {
                assert!(!row.contains("_limit"), "{name} grasp {g}: '{row}'");
            }
        }
        counts.push((torque, velocity));
    }
    assert_eq!(counts[0], (4, 0), "the paper's task 1: grasps 1, 2, 9 and 10 exceed the shoulder's 50 N·m");
    assert!(counts[1].1 > 0, "task 1 at six times the speed: {:?}", counts[1]);
}

/// The paper's scene without its `[gripper]` table, written into `dir`.
fn scene_without_gripper(dir: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(common::repo("scenes/paper.toml")).unwrap();
    let (start, end) = (text.find("[gripper]").unwrap(), text.find("[grasp_space]").unwrap());
    let urdf = common::repo("urdf/baxter.urdf");
    let text =
        format!("{}{}", &text[..start], &text[end..])
            .lines()
            .map(|l| {
                if l.starts_with("urdf =") {
                    format!("urdf = {:?}", urdf.display().to_string())
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
    let path = dir.join("no_gripper.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// No hand is assumed: without `[gripper]`, what needs one (pareto's and
/// robust's filter, the dense candidates, the friction model) exits 2 naming
/// the missing table and writes nothing; evaluate runs, its metrics those of
/// the paper's scene (the gripper does not enter them), and its report says
/// that no gripper checks were made. A `[gripper]` without its palm is refused.
#[test]
fn a_scene_without_a_gripper_is_refused_where_a_hand_is_needed() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_without_gripper(dir.path());
    let scene = scene.to_str().unwrap();
    let needs: [&[&str]; 4] = [
        &["pareto", "--task", "tasks/task1.toml"],
        &["robust", "--task", "tasks/task1.toml", "--samples", "2", "--vary", "object.position=0.01"],
        &["evaluate", "--task", "tasks/task1.toml", "--grasps", "dense"],
        &["simulate", "--task", "tasks/task1.toml", "--grasp", "3", "--grasp-model", "friction"],
    ];
    for (k, args) in needs.iter().enumerate() {
        let out = dir.path().join(format!("refused{k}"));
        let o = bin().args(*args).args(["--scene", scene, "--out"]).arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("no_gripper.toml: field 'gripper': missing"), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    let (e, paper) = (dir.path().join("e"), dir.path().join("paper"));
    let o = bin().args(["evaluate", "--task", "tasks/task1.toml", "--scene", scene, "--out"]).arg(&e).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("no gripper checks were made"));
    let report = std::fs::read_to_string(e.join("report/report.md")).unwrap();
    assert!(report.contains("The scene has no `[gripper]`: no gripper checks were made"), "{report}");
    let o = bin().args(["evaluate", "--task", "tasks/task1.toml", "--quiet", "--out"]).arg(&paper).output().unwrap();
    assert!(o.status.success());
    let runs = |d: &std::path::Path| -> Value {
        let v: Value = serde_json::from_str(&std::fs::read_to_string(d.join("report/summary.json")).unwrap()).unwrap();
        v["runs"].clone()
    };
    assert_eq!(runs(&e), runs(&paper));
    let text = std::fs::read_to_string(common::repo("scenes/paper.toml")).unwrap();
    let no_palm: String = text.lines().filter(|l| !l.starts_with("palm =")).collect::<Vec<_>>().join("\n");
    let no_palm = no_palm.replace(
        "urdf = \"../urdf/baxter.urdf\"",
        &format!("urdf = {:?}", common::repo("urdf/baxter.urdf").display().to_string()),
    );
    let path = dir.path().join("no_palm.toml");
    std::fs::write(&path, no_palm).unwrap();
    let o = bin()
        .args(["evaluate", "--task", "tasks/task1.toml", "--scene"])
        .arg(&path)
        .arg("--out")
        .arg(dir.path().join("np"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("no_palm.toml") && err.contains("missing field `palm`"), "{err}");
}

/// Pads that would touch nothing are not a grasp: with Baxter's fingers
/// ending 6 cm short of the grasp point (`finger_tip = -0.06`, the grasp 5 cm
/// below the top face, so the pads stop 1 cm above the box) every paper grasp
/// is rejected as `no_contact`, where before it passed the filter without a
/// grip margin; 4 cm short (1 cm of pad on the box) they are feasible and each
/// has a grip margin (from a 1 cm by 42 mm patch).
#[test]
fn pads_that_touch_nothing_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let at = |tip: &str| {
        common::rewritten_scene(dir.path(), "paper_friction.toml", None, |t| {
            assert!(t.contains("\nfinger_tip = 0.005 "));
            t.replace("\nfinger_tip = 0.005 ", &format!("\nfinger_tip = {tip} "))
        })
    };
    let run = |scene: &std::path::Path, out: &str| -> Value {
        let out = dir.path().join(out);
        let o = bin()
            .args(["pareto", "--task", "tasks/task2.toml", "--objectives", "tov,grip", "--quiet", "--scene"])
            .arg(scene)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_str(&std::fs::read_to_string(out.join("report/pareto_task2.json")).unwrap()).unwrap()
    };
    let short = run(&at("-0.06"), "short");
    let cands = short["candidates"].as_array().unwrap();
    assert!(cands.iter().all(|c| c["status"] == "no_contact"), "{short}");
    assert_eq!(short["rejected_by"]["no_contact"], 10);
    let touching = run(&at("-0.04"), "touching");
    let feasible: Vec<&Value> =
        touching["candidates"].as_array().unwrap().iter().filter(|c| c["feasible"] == true).collect();
    assert!(!feasible.is_empty());
    assert!(feasible.iter().all(|c| c["grip_margin"].as_f64().is_some_and(|g| g > 0.0)), "{touching}");
}
