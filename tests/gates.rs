//! Regression gates (`--check`, issue 31) through the binary: the shipped
//! scene's gates hold, a tightened gate fails naming run, figure, value and
//! limit (exit 1), bad gates are bad input (exit 2, nothing run), and the
//! JUnit XML counts agree with checks.json when read by an XML parser.

mod common;

use std::path::Path;

use common::{bin, repo};

fn run(args: &[&str], out: &Path) -> (Option<i32>, String, String) {
    let o = bin().args(args).arg("--out").arg(out).output().unwrap();
    (o.status.code(), String::from_utf8_lossy(&o.stdout).to_string(), String::from_utf8_lossy(&o.stderr).to_string())
}

/// (testcases, failures) of a JUnit file, read by quick-xml (not the writer's code).
fn junit_counts(path: &Path) -> (usize, usize) {
    use quick_xml::events::Event;
    let text = std::fs::read_to_string(path).unwrap();
    let mut reader = quick_xml::Reader::from_str(&text);
    let (mut cases, mut failures) = (0, 0);
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                b"testcase" => cases += 1,
                b"failure" => failures += 1,
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    (cases, failures)
}

fn checks_json(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("report/checks.json")).unwrap()).unwrap()
}

/// `evaluate --check` on the paper's scene: its analytic gates (statuses,
/// joint-limit margins, the README's best grasps) hold; the same gates with
/// one tightened fail with exit 1, one line per failed run naming the figure,
/// its value and the limit, and the JUnit file says the same.
#[test]
fn the_paper_gates_hold_and_a_tightened_one_fails() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ok");
    let (code, _, err) = run(&["evaluate", "--check", "--quiet"], &out);
    assert_eq!(code, Some(0), "{err}");
    let j = checks_json(&out);
    let tests = j["tests"].as_u64().unwrap() as usize;
    assert!(tests >= 30 + 30 + 9, "statuses, margins and best grasps: {tests} gates");
    assert_eq!(j["failures"], 0);
    assert_eq!(junit_counts(&out.join("report/junit.xml")), (tests, 0));

    // Task 1's smallest joint-limit margins are 0.690-0.749 rad: 0.7 fails grasps 1 and 10 (0.690, 0.695).
    let tight = dir.path().join("tight.toml");
    std::fs::write(&tight, "[checks]\nmin_limit_margin = 0.7\nbest = { \"task2:tov\" = 4 }\n").unwrap();
    let out = dir.path().join("tight");
    let t = tight.display().to_string();
    let (code, _, err) =
        run(&["evaluate", "--task", "tasks/task1.toml", "--task", "tasks/task2.toml", "--quiet", "--checks", &t], &out);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("task1:1 min_limit_margin") && err.contains("(limit >= 0.7)"), "{err}");
    assert!(err.contains("task1:10 min_limit_margin"), "{err}");
    assert!(err.contains("task2 best_tov: 5 (limit == 4)"), "{err}");
    let j = checks_json(&out);
    let failures = j["failures"].as_u64().unwrap() as usize;
    let failed: Vec<&serde_json::Value> =
        j["gates"].as_array().unwrap().iter().filter(|g| g["passed"] == false).collect();
    assert_eq!(failed.len(), failures);
    assert_eq!(junit_counts(&out.join("report/junit.xml")), (j["tests"].as_u64().unwrap() as usize, failures));
    for g in failed {
        assert!(err.contains(&format!("{} {}", g["run"].as_str().unwrap(), g["figure"].as_str().unwrap())), "{g}");
    }
}

/// `sweep --check` on two runs of task 1: grasp 9's expected `saturated`
/// holds, grasp 3's torque agreement (5.65e-4 relative RMS) passes 1e-3 and
/// fails 5e-4, naming the joint.
#[test]
fn sweep_gates_on_the_simulation() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ok");
    let args = ["sweep", "--task", "tasks/task1.toml", "--grasps", "3,9", "--no-record", "--quiet"];
    let (code, _, err) = run(&[&args[..], &["--check"]].concat(), &out);
    assert_eq!(code, Some(0), "{err}");
    let j = checks_json(&out);
    let saturated = j["gates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|g| g["run"] == "task1:9" && g["figure"] == "simulated_status")
        .expect("grasp 9's status gate");
    assert_eq!(saturated["value"], "saturated");
    let tight = dir.path().join("tight.toml");
    std::fs::write(&tight, "[checks]\nrel_rms_tau = 5e-4\nsimulated_expect = { \"task1:9\" = \"saturated\" }\n")
        .unwrap();
    let tight_s = tight.display().to_string();
    let out = dir.path().join("tight");
    let (code, _, err) = run(&[&args[..], &["--checks", &tight_s]].concat(), &out);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("task1:3 rel_rms_tau[left_"), "{err}");
    assert!(err.contains("(limit <= 0.0005)"), "{err}");
    assert!(!err.contains("task1:9 rel_rms_tau"), "a saturated run's torque is not gated: {err}");
}

/// Bad gates (a negative tolerance, NaN, an unknown run, task, joint, status or
/// objective, an unknown key, `--check` with no gates): exit 2 naming the key,
/// before anything runs (no report written).
#[test]
fn bad_gates_are_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("rel_rms_tau = -1e-3", "checks.rel_rms_tau"),
        ("max_tracking_error = nan", "checks.max_tracking_error"),
        ("simulated_expect = { \"task1:11\" = \"ok\" }", "no grasp 11 in the scene"),
        ("best = { \"task1:tov\" = 12 }", "no grasp 12 in the scene"),
        ("analytic_expect = { \"task1\" = \"ok\" }", "analytic_expect.\"task1\""),
        ("simulated_allowed = [\"fine\"]", "unknown status 'fine'"),
        ("rel_rms_tau_joint = { left_s9 = 1e-3 }", "no joint 'left_s9'"),
        ("best = { \"task1:speed\" = 1 }", "unknown objective 'speed'"),
        ("tracking = 1e-4", "unknown field `tracking`"),
        ("", "no [checks] gates"),
    ];
    for (i, (body, expect)) in cases.iter().enumerate() {
        let file = dir.path().join(format!("c{i}.toml"));
        std::fs::write(&file, format!("[checks]\n{body}\n")).unwrap();
        let out = dir.path().join(format!("out{i}"));
        let f = file.display().to_string();
        let (code, _, err) = run(&["evaluate", "--task", "tasks/task1.toml", "--quiet", "--checks", &f], &out);
        assert_eq!(code, Some(2), "{body}: {err}");
        assert!(err.contains(expect), "{body}: stderr lacks '{expect}': {err}");
        assert!(!out.join("report").exists(), "{body}: nothing runs");
    }
    // In the scene itself, a bad gate is a bad scene.
    let scene = dir.path().join("scene.toml");
    let text = std::fs::read_to_string(repo("scenes/paper.toml"))
        .unwrap()
        .replace("../urdf/baxter.urdf", &repo("urdf/baxter.urdf").display().to_string())
        .replace("rel_rms_tau = 1e-3", "rel_rms_tau = -1");
    std::fs::write(&scene, text).unwrap();
    let s = scene.display().to_string();
    let (code, _, err) = run(&["evaluate", "--scene", &s, "--quiet"], &dir.path().join("o"));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("checks.rel_rms_tau"), "{err}");
}
