//! Ctrl-C and SIGTERM in every long-running command (issue 12): each stops
//! soon after the signal (under 2 s here; 0.01-0.45 s on a quiet machine, while a
//! command that ignored it would run on for 4 s or more), exits 130, leaves no `.tmp` and no partial
//! per-run file, and (evaluate, sweep) writes a summary listing every run with
//! its status and `"interrupted": true`. One test, the commands in sequence, so
//! that no other test competes for the cores while the latency is measured.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command as StdCommand, Stdio};
use std::time::{Duration, Instant};

use assert_cmd::cargo::cargo_bin;
use common::repo;

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else { continue };
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out
}

fn spawn(args: &[&str]) -> Child {
    StdCommand::new(cargo_bin("postgrasp"))
        .current_dir(repo("."))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Wait until `ready` holds (the command is working), send `signal`, and return
/// the exit code, stderr and the seconds from the signal to the exit.
fn interrupt(mut child: Child, signal: &str, ready: impl Fn() -> bool) -> (Option<i32>, String, f64) {
    let mut polls = 0;
    while !ready() {
        assert!(polls < 6000, "not ready within 60 s");
        assert!(child.try_wait().unwrap().is_none(), "the command ended before it was interrupted");
        std::thread::sleep(Duration::from_millis(10));
        polls += 1;
    }
    let sent = Instant::now();
    assert!(StdCommand::new("kill").args([signal, &child.id().to_string()]).status().unwrap().success());
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(sent.elapsed() < Duration::from_secs(60), "still running 60 s after {signal}");
        std::thread::sleep(Duration::from_millis(2));
    };
    let latency = sent.elapsed().as_secs_f64();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    (status.code(), err, latency)
}

fn no_tmp(dir: &Path) {
    let left: Vec<_> = files(dir).into_iter().filter(|p| p.to_string_lossy().ends_with(".tmp")).collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// A task slow enough to be interrupted in the middle of a run: 40 waypoints per
/// second over 60 s (the paper's task 1 stretched).
fn slow_task(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repo("tasks/task1.toml")).unwrap();
    let slow = text
        .replace("sample_rate = 50.0", "sample_rate = 400.0")
        .replace("duration = 1.5", "duration = 15.0")
        .replace("duration = 3.0", "duration = 30.0");
    assert_ne!(slow, text);
    let path = dir.join("slow.toml");
    std::fs::write(&path, slow).unwrap();
    path
}

fn check_summary(path: &Path, runs: usize) -> usize {
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(s["interrupted"], true, "{}", path.display());
    let listed = s["runs"].as_array().unwrap();
    assert_eq!(listed.len(), runs, "every run is listed");
    listed.iter().filter(|r| r["status"] == "interrupted").count()
}

#[test]
fn every_long_command_stops_soon_after_the_signal() {
    let dir = tempfile::tempdir().unwrap();
    let slow = slow_task(dir.path());
    let slow = slow.to_str().unwrap();
    let mut latencies = Vec::new();

    // evaluate: interrupted once its first run has written its waypoints.
    let out = dir.path().join("evaluate");
    let o = out.to_str().unwrap();
    let waypoints = out.join("waypoints");
    let child = spawn(&["evaluate", "--quiet", "--task", slow, "--out", o]);
    let (code, err, t) =
        interrupt(child, "-INT", || files(&waypoints).iter().any(|p| p.extension().is_some_and(|e| e == "csv")));
    assert_eq!(code, Some(130), "evaluate: {err}");
    assert!(err.contains("evaluate interrupted"), "{err}");
    let interrupted = check_summary(&out.join("report/summary.json"), 10);
    assert!(interrupted > 0, "evaluate: every run had finished");
    assert_eq!(files(&waypoints).len(), 10 - interrupted, "a waypoint file per finished run, none for the others");
    no_tmp(&out);
    latencies.push(("evaluate", t));

    // pareto over the dense set: interrupted once it has started (its output directory exists).
    let out = dir.path().join("pareto");
    let o = out.to_str().unwrap();
    let child = spawn(&["pareto", "--quiet", "--task", slow, "--grasps", "dense", "--out", o]);
    let (code, err, t) = interrupt(child, "-INT", || out.join("report").is_dir());
    assert_eq!(code, Some(130), "pareto: {err}");
    assert!(files(&out).is_empty(), "pareto wrote a partial report: {:?}", files(&out));
    latencies.push(("pareto", t));

    // reach writes nothing before it ends: interrupted 0.3 s after its start (its scan takes minutes).
    let started = Instant::now();
    let child = spawn(&["reach", "--quiet", "--task", slow]);
    let (code, err, t) = interrupt(child, "-INT", || started.elapsed() > Duration::from_millis(300));
    assert_eq!(code, Some(130), "reach: {err}");
    assert!(err.contains("reach interrupted") && err.contains("no table printed"), "{err}");
    latencies.push(("reach", t));

    // simulate, by SIGTERM, in the middle of a long run (0.3 s after start).
    let out = dir.path().join("simulate");
    let o = out.to_str().unwrap();
    let started = Instant::now();
    let child = spawn(&["simulate", "--task", slow, "--grasp", "6", "--step-logs", "--out", o]);
    let (code, err, t) = interrupt(child, "-TERM", || started.elapsed() > Duration::from_millis(300));
    assert_eq!(code, Some(130), "simulate: {err}");
    assert!(err.contains("simulate interrupted"), "{err}");
    assert!(files(&out).is_empty(), "simulate wrote files: {:?}", files(&out));
    latencies.push(("simulate (SIGTERM)", t));

    // sweep: interrupted once its first run has written its waypoints.
    let out = dir.path().join("sweep");
    let o = out.to_str().unwrap();
    let waypoints = out.join("waypoints");
    let child = spawn(&["sweep", "--quiet", "--task", slow, "--out", o]);
    let (code, err, t) =
        interrupt(child, "-INT", || files(&waypoints).iter().any(|p| p.extension().is_some_and(|e| e == "csv")));
    assert_eq!(code, Some(130), "sweep: {err}");
    assert!(err.contains("sweep interrupted"), "{err}");
    check_summary(&out.join("report/summary.json"), 10);
    let sims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report/sim_summary.json")).unwrap()).unwrap();
    assert_eq!(sims.as_array().unwrap().len(), 10);
    for s in sims.as_array().unwrap() {
        let mcap = out.join(format!("slow_g{:02}.mcap", s["grasp"].as_u64().unwrap()));
        assert_eq!(
            mcap.exists(),
            s["status"] != "interrupted",
            "{}: a recording exactly for each finished run",
            mcap.display()
        );
    }
    no_tmp(&out);
    latencies.push(("sweep", t));

    eprintln!("seconds from the signal to the exit: {latencies:?}");
    // evaluate and sweep write their summaries and figures after the signal: 0.33 s on an idle
    // 2-core machine, 0.35-0.45 s with a nice-19 job beside, up to 1.04 s seen with a cargo-mutants run beside the suite. The
    // bound is 2 s so that a loaded machine does not fail the test; it still fails a command
    // that ignores the signal (the slow task's other nine runs take 4 s or more).
    for (what, t) in latencies {
        assert!(t < 2.0, "{what} took {t:.3} s to stop");
    }
}
