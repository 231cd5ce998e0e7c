//! `postgrasp evaluate` through the real binary.

mod common;

use common::bin;

#[test]
fn evaluate_writes_every_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = bin()
        .args(["evaluate", "--task", "tasks/task2.toml", "--grasps", "1,6,10", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("task2:") && stdout.contains("best: TOV grasp"), "{stdout}");
    for g in ["01", "06", "10"] {
        let path = out.join(format!("waypoints/task2_g{g}.csv"));
        let mut rd = csv::Reader::from_path(&path).unwrap();
        let head: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
        for col in [
            "t",
            "s",
            "phase",
            "q_left_s0",
            "v_left_w2",
            "a_left_e1",
            "tau_left_w2",
            "x",
            "qw",
            "obj_x",
            "obj_qw",
            "ux",
            "wz",
            "tov_a2",
            "effort",
            "effective_mass",
        ] {
            assert!(head.iter().any(|h| h == col), "{g}: missing column {col}");
        }
        let rows: Vec<_> = rd.records().map(|r| r.unwrap()).collect();
        assert_eq!(rows.len(), 301);
        assert_eq!(&rows[0][2], "lift");
        assert_eq!(&rows[300][2], "place");
    }
    assert!(!out.join("waypoints/task2_g02.csv").exists());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["runs"].as_array().unwrap().len(), 3);
    assert_eq!(summary["status_counts"]["ok"], 3);
    assert_eq!(summary["tasks"][0]["task"], "task2");
    assert!(summary["tasks"][0]["verdict"].as_str().unwrap().len() > 10);
    let csv = std::fs::read_to_string(out.join("report/summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);
    let md = std::fs::read_to_string(out.join("report/report.md")).unwrap();
    assert!(md.contains("## task2") && md.contains("task2_metrics.png"));
    for f in ["task2_metrics", "task2_effective_mass", "task2_effective_mass_relative"] {
        let png = std::fs::read(out.join(format!("report/{f}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{f} is a PNG");
        let svg = std::fs::read_to_string(out.join(format!("report/{f}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("grasp"), "{f} is an SVG with labels");
    }
    assert!(std::fs::read_dir(out.join("report")).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .ends_with(".tmp")));
}

#[test]
fn evaluate_json_and_quiet() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin().args(["evaluate", "--grasps", "2", "--format", "json", "--out"]).arg(dir.path()).output().unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(v["runs"].as_array().unwrap().len(), 3, "three embedded tasks x one grasp");
    let o = bin().args(["evaluate", "--grasps", "2", "--quiet", "--out"]).arg(dir.path()).output().unwrap();
    assert!(o.status.success() && o.stdout.is_empty());
}

#[test]
fn evaluate_bad_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--grasps", "11"], "no grasp 11"),
        (vec!["--task", "tasks/no_such_task.toml"], "tasks/no_such_task.toml"),
        (vec!["--scene", "tests/corpus/urdf/zero_axis.urdf"], "zero_axis.urdf"),
    ];
    for (args, expect) in cases {
        let o = bin().arg("evaluate").args(&args).arg("--out").arg(dir.path()).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expect) && !stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    // An output directory that cannot be created (a file is in the way).
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, "x").unwrap();
    let o = bin().args(["evaluate", "--grasps", "1", "--out"]).arg(blocker.join("sub")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot create output directory"));
}

/// Same inputs, different thread counts: byte-identical files.
#[test]
fn evaluate_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    for (out, threads) in [(&a, "1"), (&b, "2")] {
        let o = bin()
            .env("RAYON_NUM_THREADS", threads)
            .args(["evaluate", "--grasps", "1,5", "--quiet", "--out"])
            .arg(out)
            .output()
            .unwrap();
        assert!(o.status.success());
    }
    for f in [
        "report/summary.json",
        "report/summary.csv",
        "report/report.md",
        "report/task1_metrics.svg",
        "report/task3_effective_mass.png",
        "waypoints/task2_g05.csv",
    ] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f} differs");
    }
}
