//! One grasp selection for every command (issue 24): `--grasps SOURCE[:IDS]`
//! parsed, resolved to the same grasps by every command, label-named outputs,
//! and the chosen grasps of `pareto` read back by `pareto` and `sweep`.

mod common;

use common::bin;
use postgrasp::planning::{file_safe, GraspSelection, GraspSource};

fn parse(s: &str) -> GraspSelection {
    s.parse().unwrap_or_else(|e| panic!("{s}: {e}"))
}

#[test]
fn the_grammar_reads_every_form_and_prints_it_back() {
    let ids = |v: &[&str]| Some(v.iter().map(|s| s.to_string()).collect::<Vec<_>>());
    let cases: [(&str, GraspSource, Option<Vec<String>>); 8] = [
        ("paper", GraspSource::Scene, None),
        ("scene", GraspSource::Scene, None),
        ("1,4", GraspSource::Scene, ids(&["1", "4"])),
        ("paper:1,4", GraspSource::Scene, ids(&["1", "4"])),
        ("dense", GraspSource::Dense, None),
        ("dense:top_close-x+_y=-0.035", GraspSource::Dense, ids(&["top_close-x+_y=-0.035"])),
        ("planner.CSV", GraspSource::File("planner.CSV".into()), None),
        (
            "dir:with:colons/planner.json:g7,g9",
            GraspSource::File("dir:with:colons/planner.json".into()),
            ids(&["g7", "g9"]),
        ),
    ];
    for (text, source, want) in cases {
        let s = parse(text);
        assert_eq!((&s.source, &s.ids), (&source, &want), "{text}");
        assert_eq!(parse(&s.to_string()), s, "{text} -> {s}");
    }
    for bad in ["", "paper:", "paper:1,,2", "nonsense", "planner.txt:3", "dense:a,"] {
        assert!(bad.parse::<GraspSelection>().is_err(), "'{bad}' was accepted");
    }
    assert_eq!(file_safe("top close-x+ y=-0.035"), "top_close-x+_y=-0.035");
    assert_eq!(file_safe("a/b\\c:d"), "a_b_c_d");
    assert_eq!(file_safe(".hidden"), "_.hidden");
}

/// A label, its file-safe form and its position name one grasp: the same run
/// (equal metrics) through `evaluate`, whichever is typed; outputs are named
/// by the label.
#[test]
fn labels_positions_and_file_safe_forms_name_the_same_grasp() {
    let dir = tempfile::tempdir().unwrap();
    let dense_label = "top close-x+ y=-0.035";
    let mut summaries = Vec::new();
    for (k, sel) in
        [format!("dense:{dense_label}"), format!("dense:{}", file_safe(dense_label)), "dense:20".to_string()]
            .iter()
            .enumerate()
    {
        let out = dir.path().join(format!("e{k}"));
        let o = bin()
            .args(["evaluate", "--task", "tasks/task1.toml", "--grasps", sel, "--quiet", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{sel}: {}", String::from_utf8_lossy(&o.stderr));
        let files: Vec<String> = common::files_under(&out.join("waypoints")).into_keys().collect();
        summaries.push((files, std::fs::read_to_string(out.join("report/summary.csv")).unwrap()));
    }
    let dense = postgrasp::planning::Scene::from_file(&common::repo("scenes/paper.toml")).unwrap().dense_grasps();
    assert_eq!(dense[19].label, dense_label, "position 20 of the dense set");
    assert_eq!(summaries[0].0, vec![format!("task1_{}.csv", file_safe(dense_label))]);
    assert!(summaries.iter().all(|s| s == &summaries[0]), "{summaries:?}");
}

/// `simulate --grasps FILE:ID` runs a planner's candidate and names its
/// recording by the id; a selection of more than one grasp is refused.
#[test]
fn simulate_runs_a_planners_candidate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let o = bin()
        .args([
            "simulate",
            "--task",
            "tasks/task2.toml",
            "--grasps",
            "scenes/example_candidates.csv:top_centre",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mcap = std::fs::read(out.join("task2_top_centre.mcap")).unwrap();
    common::validate_mcap(&mcap).unwrap();
    for (sel, says) in [
        ("dense", "simulate runs one grasp, this names 470"),
        ("scenes/example_candidates.csv:nope", "no grasp of scenes/example_candidates.csv is labelled 'nope'"),
        ("paper:11", "there is no grasp 11"),
    ] {
        let o = bin()
            .args(["simulate", "--task", "tasks/task2.toml", "--grasps", sel, "--out"])
            .arg(dir.path().join("x"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{sel}: {err}");
        assert!(err.contains(says), "{sel}: {err}");
    }
}

/// `pareto` writes its chosen grasps (front, weighted-sum choice, knee) as a
/// candidate file; `pareto` on that file finds the same metrics for each
/// (to 1e-12, the poses going through their shortest decimal form) and the
/// same front, and `sweep --grasps` simulates them with label-named files.
#[test]
fn pareto_chosen_grasps_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("p1");
    let run = |grasps: &str, out: &std::path::Path| {
        let o = bin()
            .args(["pareto", "--task", "tasks/task2.toml", "--grasps", grasps, "--quiet", "--out"])
            .arg(out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{grasps}: {}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&std::fs::read(out.join("report/pareto_task2.json")).unwrap())
            .unwrap()
    };
    let a = run("dense", &first);
    let chosen = first.join("report/pareto_task2_chosen.csv");
    let b = run(chosen.to_str().unwrap(), &dir.path().join("p2"));
    let label_of = |r: &serde_json::Value, n: &serde_json::Value| {
        r["candidates"].as_array().unwrap().iter().find(|c| &c["grasp"] == n).unwrap()["label"].clone()
    };
    let front_a: Vec<_> = a["front"].as_array().unwrap().iter().map(|n| label_of(&a, n)).collect();
    let front_b: Vec<_> = b["front"].as_array().unwrap().iter().map(|n| label_of(&b, n)).collect();
    assert!(!front_a.is_empty());
    assert_eq!(front_a, front_b, "the front of the chosen grasps is the front they came from");
    assert_eq!(label_of(&a, &a["knee"]), label_of(&b, &b["knee"]));
    for c in b["candidates"].as_array().unwrap() {
        let o = a["candidates"].as_array().unwrap().iter().find(|x| x["label"] == c["label"]).unwrap();
        assert_eq!(o["status"], c["status"]);
        for k in ["h_tov", "h_tme", "h_tem"] {
            let (x, y) = (o[k].as_f64().unwrap(), c[k].as_f64().unwrap());
            assert!((x - y).abs() <= 1e-12 * x.abs(), "{}: {k} {x} vs {y}", c["label"]);
        }
    }
    let out = dir.path().join("sweep");
    let sel = format!("{}:1,2", chosen.display());
    let o = bin()
        .args(["sweep", "--task", "tasks/task2.toml", "--grasps", &sel, "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let files: Vec<String> =
        common::files_under(&out).into_keys().filter(|f| f.ends_with(".mcap") || f.starts_with("waypoints")).collect();
    let stems: Vec<String> =
        front_a.iter().take(2).map(|l| format!("task2_{}", file_safe(l.as_str().unwrap()))).collect();
    for s in &stems {
        assert!(
            files.contains(&format!("{s}.mcap")) && files.contains(&format!("waypoints/{s}.csv")),
            "{s} in {files:?}"
        );
    }
    let sim: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report/sim_summary.json")).unwrap()).unwrap();
    let labels: Vec<&serde_json::Value> = sim.as_array().unwrap().iter().map(|r| &r["label"]).collect();
    assert_eq!(labels, front_a.iter().take(2).collect::<Vec<_>>(), "sim_summary.json names the grasps by label");
}

/// `sweep` simulates the candidates the scene's hand can take and no other:
/// a grasp that `pareto` rejects for its geometry (here the can's dense set:
/// grasps across its height put the lower finger's 10 mm into the table, by
/// the scene's finger thickness, since its pad is at the can's bottom; grasps
/// 1 cm off its axis put a finger 1.6 mm into it) is `infeasible` in
/// `sim_summary.csv`, with `pareto`'s own words, and writes no recording;
/// `evaluate` marks the same reason beside the row. Before, 38 of the 96 such
/// runs of the three tasks simulated "ok": the pads do not collide with the
/// table, and a welded grasp has no fingers.
#[test]
fn sweep_simulates_only_what_the_hand_can_take() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, task, grasps) = ("scenes/can.toml", "tasks/task1.toml", "dense:1,2,13,28");
    let o = bin()
        .args(["pareto", "--scene", scene, "--task", task, "--grasps", grasps, "--quiet", "--out"])
        .arg(dir.path().join("p"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = |path: std::path::PathBuf| -> Vec<csv::StringRecord> {
        let text = std::fs::read_to_string(path).unwrap();
        let body: String = text.lines().filter(|l| !l.starts_with('#')).map(|l| format!("{l}\n")).collect();
        csv::Reader::from_reader(body.as_bytes()).records().map(|r| r.unwrap()).collect()
    };
    // Pareto's candidates: (label, status, reason).
    let pareto: Vec<(String, String, String)> = rows(dir.path().join("p/report/pareto_task1.csv"))
        .iter()
        .map(|r| (r[1].to_string(), r[11].to_string(), r[12].to_string()))
        .collect();
    let statuses: Vec<&str> = pareto.iter().map(|p| p.1.as_str()).collect();
    assert_eq!(statuses, ["in_object", "ok", "table_collision", "table_collision"], "{pareto:?}");
    assert!(pareto[2].2.ends_with("is 0.0100 m inside the table"), "{}", pareto[2].2);
    let out = dir.path().join("s");
    let o = bin()
        .args(["sweep", "--scene", scene, "--task", task, "--grasps", grasps, "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sim = rows(out.join("report/sim_summary.csv"));
    assert_eq!(sim.len(), 4);
    for ((label, status, reason), s) in pareto.iter().zip(&sim) {
        assert_eq!(&s[2], label);
        let mcap = out.join(format!("task1_{}.mcap", file_safe(label)));
        // Columns 6 to 11: tracking, object path and place errors, saturated steps,
        // replay max and RMS; a run that never ran leaves them empty, not 0.
        let figures: Vec<&str> = (6..=11).map(|i| &s[i]).collect();
        if status == "ok" {
            assert_eq!(&s[3], "ok", "{label}: {:?}", s);
            assert!(mcap.exists(), "{label} was simulated and recorded");
            assert!(figures.iter().all(|f| f.parse::<f64>().is_ok_and(f64::is_finite)), "{label}: {figures:?}");
            assert_eq!(figures[3], "0", "{label}: never saturated");
        } else {
            assert_eq!(figures, [""; 6], "{label}: not simulated, no figures");
            assert_eq!(&s[3], "infeasible", "{label}: {:?}", s);
            assert_eq!(s[4].to_string(), format!("infeasible, not simulated: {reason}"));
            assert_eq!(&s[5], "0", "{label}: no steps");
            assert!(!mcap.exists(), "{label}: no recording");
            assert!(stdout.contains(reason.as_str()), "the tables say it: {reason}\n{stdout}");
        }
    }
    assert!(stdout.contains("4 simulated runs: 3 infeasible, 1 ok"), "{stdout}");
    // simulate on the one it rejects in the object: the same status, and it claims no file.
    let out = dir.path().join("one");
    let o = bin()
        .args(["simulate", "--scene", scene, "--task", task, "--grasps", "dense:1", "--step-logs", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains(&format!("infeasible, not simulated: {}", pareto[0].2)), "{stdout}");
    assert!(!stdout.contains("wrote"), "nothing was written:\n{stdout}");
    // (The output folders are made before the run; they hold no file.)
    let files: Vec<String> = common::files_under(&out).into_keys().collect();
    assert!(files.is_empty(), "{files:?}");
}
