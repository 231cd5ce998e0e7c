//! Faults during runs and determinism across the CLI (issue 7).

mod common;

use std::process::{Command as StdCommand, Stdio};
use std::time::Duration;

use assert_cmd::cargo::cargo_bin;
use common::repo;
use postgrasp::export::plots;

/// Figures of runs that produced nothing (interrupted, failed) still render, promptly.
#[test]
fn plots_of_empty_data_render() {
    let joints = ["a", "b"];
    let empty: Vec<Vec<f64>> = vec![vec![], vec![]];
    assert!(plots::torque_comparison("empty", &joints, &[], &empty, &empty).is_ok());
    assert!(plots::effective_mass_heatmap("empty", &[1, 2], &empty).is_ok());
    assert!(plots::normalised_metrics("empty", &[1, 2], &[None, None]).is_ok());
    let inf = vec![vec![f64::INFINITY, 1.0]];
    assert!(plots::effective_mass_heatmap("inf", &[1], &inf).is_ok());
}

/// Two sweeps with the same inputs, on 1 and on 2 threads: byte-identical CSV, JSON, Markdown, figures and MCAP.
#[test]
fn sweep_outputs_are_identical_whatever_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    for (name, threads) in [("one", "1"), ("two", "2")] {
        let o = StdCommand::new(cargo_bin("postgrasp"))
            .current_dir(repo("."))
            .env("RAYON_NUM_THREADS", threads)
            .args(["sweep", "--task", "tasks/task3.toml", "--grasps", "2,6", "--quiet", "--step-logs", "--out"])
            .arg(dir.path().join(name))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (a, b) = (common::files_under(&dir.path().join("one")), common::files_under(&dir.path().join("two")));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert!(a.keys().any(|k| k.ends_with(".mcap")) && a.keys().any(|k| k.starts_with("sim/")));
    for (k, v) in &a {
        assert!(v == &b[k], "{k} differs between 1 and 2 threads");
    }
}

/// Ctrl-C during a sweep: exit 130, finished runs complete and listed, nothing
/// half-written under a final name, the summary says the sweep was interrupted.
#[test]
fn ctrl_c_during_a_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut child = StdCommand::new(cargo_bin("postgrasp"))
        .current_dir(repo("."))
        .args(["sweep", "--quiet", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Interrupt once the first run has finished and been written (an observable
    // event, not a guess at the machine's speed): the others are still running.
    let mut polls = 0;
    while !out.is_dir()
        || !std::fs::read_dir(&out).unwrap().any(|e| e.unwrap().path().extension().is_some_and(|x| x == "mcap"))
    {
        assert!(polls < 6000, "no run finished within 60 s");
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended before it was interrupted");
        std::thread::sleep(Duration::from_millis(10));
        polls += 1;
    }
    let killed = StdCommand::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let mut waited = 0;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(waited < 600, "the sweep did not stop within 60 s of Ctrl-C");
        std::thread::sleep(Duration::from_millis(100));
        waited += 1;
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut stderr).unwrap();
    assert_eq!(status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("sweep interrupted") && !stderr.contains("panicked"), "{stderr}");
    let all = common::files_under(&out);
    assert!(all.keys().all(|k| !k.ends_with(".tmp")), "a .tmp file was left");
    let summary: serde_json::Value = serde_json::from_slice(&all["report/summary.json"]).unwrap();
    assert_eq!(summary["interrupted"], true);
    let sims: serde_json::Value = serde_json::from_slice(&all["report/sim_summary.json"]).unwrap();
    let sims = sims.as_array().unwrap();
    assert_eq!(sims.len(), 30, "every run is listed");
    let mut interrupted = 0;
    for s in sims {
        let stem = format!("{}_g{:02}", s["task"].as_str().unwrap(), s["grasp"].as_u64().unwrap());
        let has_files = all.contains_key(&format!("{stem}.mcap"));
        if s["status"] == "interrupted" {
            interrupted += 1;
            assert!(!all.contains_key(&format!("{stem}.mcap")), "{stem}: interrupted but written");
        } else {
            assert!(has_files, "{stem}: finished but not written");
            let bytes = &all[&format!("{stem}.mcap")];
            assert!(mcap::MessageStream::new(bytes).unwrap().all(|m| m.is_ok()), "{stem}.mcap is complete");
        }
    }
    assert!(interrupted > 0, "the interrupt came after every run had finished");
}

/// A failing write (disk full: the temp file is /dev/full) names the file and leaves nothing under the final name.
#[test]
fn full_disk_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("summary.json");
    let tmp = postgrasp::output::tmp_path(&path);
    std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
    let err = postgrasp::output::write_atomic(&path, |w| w.write_all(&[b'x'; 1 << 16])).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("summary.json") && msg.contains("No space left"), "{msg}");
    assert!(!path.exists(), "nothing under the final name");
    assert!(std::fs::symlink_metadata(&tmp).is_err(), "the temp file is removed");
}
