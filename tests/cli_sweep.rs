//! `postgrasp simulate` and `postgrasp sweep` through the real binary (reduced runs).

mod common;

use common::bin;

#[test]
fn sweep_writes_analytic_and_simulated_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    let o = bin()
        .args(["sweep", "--task", "tasks/task3.toml", "--grasps", "4,10", "--step-logs", "--out"])
        .arg(out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("2 simulated runs: 1 diverged, 1 ok"), "{stdout}");
    let mut rd = csv::Reader::from_path(out.join("sim/task3_g04.csv")).unwrap();
    let head: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    for col in [
        "t",
        "phase",
        "attached",
        "q_left_s0",
        "v_left_w2",
        "q_ref_left_e1",
        "v_ref_left_e1",
        "a_ref_left_e1",
        "tau_left_s1",
        "tau_ff_left_s1",
        "obj_x",
        "obj_qw",
    ] {
        assert!(head.iter().any(|h| h == col), "missing column {col}");
    }
    let rows: Vec<_> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 12601, "3 + 1.5 + 0.3 + 6 + 0.3 + 1.5 s at 1 kHz, plus the last sample");
    let phases: std::collections::BTreeSet<&str> = rows.iter().map(|r| r.get(1).unwrap()).collect();
    for p in ["approach", "descend", "grasp", "lift", "move", "place", "release", "retreat"] {
        assert!(phases.contains(p), "phase {p}");
    }
    let sims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report/sim_summary.json")).unwrap()).unwrap();
    assert_eq!(sims[0]["status"], "ok");
    assert_eq!(sims[1]["status"], "diverged");
    assert!(out.join("report/sim_summary.csv").exists() && out.join("report/summary.json").exists());
    let md = std::fs::read_to_string(out.join("report/report.md")).unwrap();
    assert!(md.contains("Simulation versus the analytic core") && md.contains("sim_torques_task3_g04.png"), "{md}");
    let png = std::fs::read(out.join("report/sim_torques_task3_g04.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    // The page names each run's recording, a file that exists beside report/.
    let page = std::fs::read_to_string(out.join("report/index.html")).unwrap();
    for g in ["04", "10"] {
        let name = format!("task3_g{g}.mcap");
        assert!(out.join(&name).is_file() && page.contains(&format!("\"recording\":\"{name}\"")), "{name}");
    }
}

#[test]
fn simulate_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin()
        .args(["simulate", "--task", "tasks/task2.toml", "--grasp", "3", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("task2") && stdout.contains(" ok"), "{stdout}");
    // Lean by default: the recording, no per-step CSV.
    assert!(dir.path().join("task2_g03.mcap").exists());
    assert!(!dir.path().join("sim").exists(), "per-step logs are opt-in");
    let o = bin()
        .args(["simulate", "--task", "tasks/task2.toml", "--grasp", "3", "--step-logs", "--no-record", "--out"])
        .arg(dir.path().join("logs"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rd = csv::Reader::from_path(dir.path().join("logs/sim/task2_g03.csv")).unwrap();
    assert!(rd.headers().unwrap().iter().any(|h| h == "tau_ff_left_s1"));
    assert!(!dir.path().join("logs/task2_g03.mcap").exists());
    let o = bin()
        .args(["simulate", "--task", "tasks/task2.toml", "--grasp", "0", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no grasp 0"));
}
