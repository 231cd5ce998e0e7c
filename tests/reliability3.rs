//! Reliability, round 3 (issue 25): each case below broke before its fix
//! (stack overflow, unbounded `dynamics`, a device replaced by a rename, two
//! runs mixing files in one folder, corrupted or stale shards merged) and is
//! reproduced here through the binary.

mod common;

use std::io::Read;
use std::path::Path;
use std::process::{Command as StdCommand, Stdio};
use std::time::{Duration, Instant};

use assert_cmd::cargo::cargo_bin;
use common::{bin, repo};

fn stderr_of(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn no_tmp(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        assert!(!p.to_string_lossy().ends_with(".tmp"), "left {}", p.display());
        if p.is_dir() {
            no_tmp(&p);
        }
    }
}

/// A URDF nested 20,000 elements deep overflowed roxmltree's recursive
/// tokenizer (exit 134); now `dynamics` and `evaluate` (through the scene)
/// refuse it with exit 2 naming the file and the bound.
#[test]
fn deeply_nested_xml_is_an_error_not_a_stack_overflow() {
    let dir = tempfile::tempdir().unwrap();
    let n = 20_000;
    let urdf = dir.path().join("deep.urdf");
    std::fs::write(
        &urdf,
        format!("<robot name=\"x\">{}{}<link name=\"l0\"/></robot>", "<a>".repeat(n), "</a>".repeat(n)),
    )
    .unwrap();
    let o = bin()
        .args(["dynamics", "--urdf"])
        .arg(&urdf)
        .args(["--tip", "l0", "--input", "examples/states/ur5.csv", "--output"])
        .arg(dir.path().join("o.csv"))
        .output()
        .unwrap();
    let err = stderr_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("deep.urdf") && err.contains("nested deeper than 256"), "{err}");
    let scene = dir.path().join("scene.toml");
    let text = std::fs::read_to_string(repo("scenes/paper.toml")).unwrap().replace("../urdf/baxter.urdf", "deep.urdf");
    std::fs::write(&scene, text).unwrap();
    let o = bin().args(["evaluate", "--scene"]).arg(&scene).arg("--out").arg(dir.path().join("out")).output().unwrap();
    let err = stderr_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("nested deeper than 256"), "{err}");
}

/// A 10,000-joint chain (a 10⁸-cell row) and a 300,000-row table are refused
/// before any row is computed, naming the limit; with `--allow-large` the long
/// table streams, and SIGTERM stops it (exit 130, nothing under the output's
/// name, no temp file).
#[test]
fn dynamics_is_bounded_and_interruptible() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let n = 10_000;
    let mut urdf = String::from("<robot name=\"long\"><link name=\"l0\"/>");
    let inertial = "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
    for i in 1..=n {
        urdf.push_str(&format!("<link name=\"l{i}\">{inertial}</link><joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 1 0\"/><limit effort=\"10\" velocity=\"1\" lower=\"-3\" upper=\"3\"/></joint>", i - 1));
    }
    urdf.push_str("</robot>");
    std::fs::write(d.join("long.urdf"), urdf).unwrap();
    let header: Vec<String> = ["q", "v", "a"].iter().flat_map(|p| (1..=n).map(move |i| format!("{p}_j{i}"))).collect();
    std::fs::write(d.join("long.csv"), format!("{}\n{}\n", header.join(","), vec!["0.1"; 3 * n].join(","))).unwrap();
    let o = bin()
        .args(["dynamics", "--urdf"])
        .arg(d.join("long.urdf"))
        .args(["--tip", "l10000", "--input"])
        .arg(d.join("long.csv"))
        .arg("--output")
        .arg(d.join("long_out.csv"))
        .output()
        .unwrap();
    let err = stderr_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("10000 joints") && err.contains("over the limit of 20000000"), "{err}");
    assert!(!d.join("long_out.csv").exists());

    let rows = std::fs::read_to_string(repo("examples/states/baxter_left.csv")).unwrap();
    let mut lines = rows.lines();
    let head = lines.next().unwrap();
    let body: Vec<&str> = lines.collect();
    let mut big = String::from(head);
    big.push('\n');
    for i in 0..300_000 {
        big.push_str(body[i % body.len()]);
        big.push('\n');
    }
    std::fs::write(d.join("big.csv"), big).unwrap();
    let out = d.join("big_out.csv");
    let o = bin()
        .args(["dynamics", "--arm", "left", "--input"])
        .arg(d.join("big.csv"))
        .arg("--output")
        .arg(&out)
        .output()
        .unwrap();
    let err = stderr_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("300000 rows") && err.contains("--allow-large"), "{err}");

    let mut child = StdCommand::new(cargo_bin("postgrasp"))
        .current_dir(repo("."))
        .args(["dynamics", "--arm", "left", "--allow-large", "--input"])
        .arg(d.join("big.csv"))
        .arg("--output")
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the temp file grows (rows are being written), then SIGTERM.
    let started = Instant::now();
    loop {
        let writing = std::fs::read_dir(d).unwrap().any(|e| {
            let p = e.unwrap().path();
            p.to_string_lossy().ends_with(".tmp") && p.metadata().is_ok_and(|m| m.len() > 0)
        });
        if writing {
            break;
        }
        assert!(child.try_wait().unwrap().is_none(), "dynamics ended before it was signalled");
        assert!(started.elapsed() < Duration::from_secs(60), "no rows written within 60 s");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(StdCommand::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(!out.exists(), "nothing under the output's name");
    no_tmp(d);
}

/// `--output /dev/null` used to replace the device with a regular file (the
/// atomic rename); a device, a FIFO or a directory is now refused (exit 2),
/// and stays what it was.
#[test]
fn an_output_that_is_not_a_regular_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    assert!(StdCommand::new("mkfifo").arg(&fifo).status().unwrap().success());
    for target in [Path::new("/dev/null"), fifo.as_path(), dir.path()] {
        let o = bin()
            .args(["dynamics", "--arm", "left", "--input", "examples/states/baxter_left.csv", "--output"])
            .arg(target)
            .output()
            .unwrap();
        let err = stderr_of(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", target.display());
        assert!(err.contains("not a regular file"), "{err}");
    }
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device(), "/dev/null is still a device");
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    // An input that is not a regular file is refused before it is read.
    let o = bin()
        .args(["dynamics", "--arm", "left", "--input", "/dev/zero", "--output"])
        .arg(dir.path().join("o.csv"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr_of(&o));
    let scene = dir.path().join("scene.toml");
    std::os::unix::fs::symlink("/dev/zero", &scene).unwrap();
    let o = bin().args(["evaluate", "--scene"]).arg(&scene).arg("--out").arg(dir.path().join("out")).output().unwrap();
    let err = stderr_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("not a regular file"), "{err}");
}

/// Two runs into one `--out` used to mix their rows: a run into a folder that
/// another process holds is refused (exit 2, naming the holder's process id)
/// and writes nothing; a run's files then equal a lone run's; the lock dies
/// with its holder (a SIGKILLed run does not block the next).
#[test]
fn one_run_per_output_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let args = ["evaluate", "--task", "tasks/task1.toml", "--quiet", "--out"];
    // This test holds the folder as a run would (an OS lock from another process).
    let held = postgrasp::output::prepare_out_dir(&out, &["report"]).unwrap();
    let second = bin().args(args).arg(&out).output().unwrap();
    let err = stderr_of(&second);
    assert_eq!(second.status.code(), Some(2), "{err}");
    assert!(
        err.contains("in use by another postgrasp run") && err.contains(&format!("process {}", std::process::id())),
        "{err}"
    );
    assert!(!out.join("report/summary.csv").exists(), "the refused run wrote nothing");
    drop(held);
    assert!(!out.join(".postgrasp.lock").exists(), "the lock file is removed when its holder ends");
    let first = bin().args(args).arg(&out).output().unwrap();
    assert!(first.status.success(), "{}", stderr_of(&first));
    assert!(!out.join(".postgrasp.lock").exists(), "the lock file is removed when its run ends");
    // The first run's files equal a lone run's.
    let alone = dir.path().join("alone");
    assert!(bin().args(args).arg(&alone).output().unwrap().status.success());
    for f in ["report/summary.csv", "waypoints/task1_g05.csv"] {
        assert_eq!(std::fs::read(out.join(f)).unwrap(), std::fs::read(alone.join(f)).unwrap(), "{f}");
    }
    // A holder killed by SIGKILL leaves its lock file but not its lock.
    let mut killed = StdCommand::new(cargo_bin("postgrasp"))
        .current_dir(repo("."))
        .args(args)
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    while std::fs::read_to_string(out.join(".postgrasp.lock")).map_or(true, |t| t.trim() != killed.id().to_string()) {
        assert!(killed.try_wait().unwrap().is_none(), "the run ended before it was killed");
        std::thread::sleep(Duration::from_millis(1));
    }
    killed.kill().unwrap();
    killed.wait().unwrap();
    let again = bin().args(args).arg(&out).output().unwrap();
    assert!(again.status.success(), "{}", stderr_of(&again));
}

/// Runs `postgrasp` with `args` in `dir`'s parent-relative setting; panics unless it exits 0.
fn run_ok(args: &[&str], out: &Path) {
    let o = bin().args(args).arg("--out").arg(out).arg("--quiet").output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", stderr_of(&o));
}

fn merge(inputs: &[&Path], out: &Path) -> (Option<i32>, String) {
    let o = bin().arg("merge").args(inputs).arg("--out").arg(out).output().unwrap();
    (o.status.code(), stderr_of(&o))
}

/// Every single-bit flip of a shard file (every bit of every byte, 8976 for
/// this 1122-byte shard) is refused before anything is decoded: CBOR has no checksum,
/// the shard's SHA-256 trailer does. Through the binary for a few; the intact
/// split merges.
#[test]
fn merge_refuses_every_bit_flip_of_a_shard() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base =
        ["robust", "--task", "tasks/task1.toml", "--grasps", "4,5", "--samples", "2", "--vary", "object.mass=0.1"];
    for k in 1..=2 {
        let s = format!("{k}/2");
        let mut a = base.to_vec();
        a.extend(["--shard", &s]);
        run_ok(&a, &d.join(format!("s{k}")));
    }
    let shard = d.join("s1/shards/robust_1_of_2.bin");
    let bytes = std::fs::read(&shard).unwrap();
    let mut flips = 0;
    for (i, (offset, bit)) in (0..bytes.len()).flat_map(|o| (0..8).map(move |b| (o, b))).enumerate() {
        let mut bad = bytes.clone();
        bad[offset] ^= 1 << bit;
        let path = d.join("flipped.bin");
        std::fs::write(&path, &bad).unwrap();
        let err = postgrasp::study::read_verified(&path).unwrap_err().to_string();
        assert!(err.contains("SHA-256"), "flip at byte {offset}: {err}");
        flips += 1;
        if i % 400 == 0 {
            std::fs::create_dir_all(d.join("f/shards")).unwrap();
            std::fs::write(d.join("f/shards/robust_1_of_2.bin"), &bad).unwrap();
            let (code, err) = merge(&[&d.join("f"), &d.join("s2")], &d.join("m_bad"));
            assert_eq!(code, Some(2), "flip at byte {offset} merged: {err}");
        }
    }
    assert_eq!(flips, 8 * bytes.len(), "every bit of the shard flipped once");
    assert!(flips > 313, "{flips} flips tried");
    let truncated = d.join("f/shards/robust_1_of_2.bin");
    std::fs::write(&truncated, &bytes[..bytes.len() - 1]).unwrap();
    assert_eq!(merge(&[&d.join("f"), &d.join("s2")], &d.join("m_bad")).0, Some(2), "a truncated shard");
    let (code, err) = merge(&[&d.join("s1"), &d.join("s2")], &d.join("m"));
    assert_eq!(code, Some(0), "{err}");
}

/// The URDF is among a shard's inputs: a link mass changed between the shards
/// and the merge is refused, naming the URDF.
#[test]
fn merge_refuses_shards_run_on_another_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::copy(repo("urdf/baxter.urdf"), d.join("baxter.urdf")).unwrap();
    let text =
        std::fs::read_to_string(repo("scenes/paper.toml")).unwrap().replace("../urdf/baxter.urdf", "baxter.urdf");
    std::fs::write(d.join("scene.toml"), text).unwrap();
    let scene = d.join("scene.toml").display().to_string();
    let base = ["pareto", "--scene", &scene, "--task", "tasks/task1.toml", "--grasps", "4,5"];
    run_ok(&[&base[..], &["--shard", "1/2"]].concat(), &d.join("s1"));
    let urdf = std::fs::read_to_string(d.join("baxter.urdf")).unwrap();
    let first_mass = urdf.find("<mass value=\"").unwrap() + "<mass value=\"".len();
    let mut changed = urdf.clone();
    changed.insert(first_mass, '1');
    std::fs::write(d.join("baxter.urdf"), changed).unwrap();
    run_ok(&[&base[..], &["--shard", "2/2"]].concat(), &d.join("s2"));
    let (code, err) = merge(&[&d.join("s1"), &d.join("s2")], &d.join("m"));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("baxter.urdf"), "{err}");
}

/// A candidate file edited between the shards of a split (`sweep --grasps
/// FILE:IDS`, `pareto --grasps FILE`): merge refuses, naming the file. Before
/// the sweep's digests took the candidate file, this merged with exit 0.
#[test]
fn merge_refuses_shards_run_on_another_candidate_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let file = d.join("planner.csv");
    std::fs::copy(repo("scenes/example_candidates.csv"), &file).unwrap();
    let sel = format!("{}:1,2", file.display());
    for (command, extra) in [("sweep", &["--no-record"][..]), ("pareto", &[][..])] {
        std::fs::copy(repo("scenes/example_candidates.csv"), &file).unwrap();
        let base = [command, "--task", "tasks/task2.toml", "--grasps", &sel];
        let s1 = d.join(format!("{command}1"));
        let s2 = d.join(format!("{command}2"));
        run_ok(&[&base[..], extra, &["--shard", "1/2"]].concat(), &s1);
        let text = std::fs::read_to_string(&file).unwrap().replace("top_end,0,0.2,", "top_end,0,0.19,");
        std::fs::write(&file, text).unwrap();
        run_ok(&[&base[..], extra, &["--shard", "2/2"]].concat(), &s2);
        let (code, err) = merge(&[&s1, &s2], &d.join(format!("{command}_merged")));
        assert_eq!(code, Some(2), "{command}: {err}");
        assert!(err.contains("planner.csv"), "{command}: {err}");
    }
}

/// A sweep shard lists its per-run files with sizes and SHA-256: a truncated
/// recording, a deleted waypoint file or an edited CSV is refused by merge,
/// and nothing is written.
#[test]
fn merge_verifies_a_sweep_shards_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = ["sweep", "--task", "tasks/task1.toml", "--grasps", "5,6"];
    for k in 1..=2 {
        let s = format!("{k}/2");
        run_ok(&[&base[..], &["--shard", &s]].concat(), &d.join(format!("s{k}")));
    }
    let pristine = d.join("pristine");
    for k in 1..=2 {
        let from = d.join(format!("s{k}"));
        let to = pristine.join(format!("s{k}"));
        for sub in ["", "waypoints", "shards"] {
            std::fs::create_dir_all(to.join(sub)).unwrap();
            for e in std::fs::read_dir(from.join(sub)).unwrap() {
                let p = e.unwrap().path();
                if p.is_file() {
                    std::fs::copy(&p, to.join(sub).join(p.file_name().unwrap())).unwrap();
                }
            }
        }
    }
    let restore = || {
        for k in 1..=2 {
            for sub in ["", "waypoints"] {
                for e in std::fs::read_dir(pristine.join(format!("s{k}")).join(sub)).unwrap() {
                    let p = e.unwrap().path();
                    if p.is_file() {
                        std::fs::copy(&p, d.join(format!("s{k}")).join(sub).join(p.file_name().unwrap())).unwrap();
                    }
                }
            }
        }
    };
    let mcap = d.join("s1/task1_g05.mcap");
    let csv = d.join("s2/waypoints/task1_g06.csv");
    type Break<'a> = (&'a str, Box<dyn Fn() + 'a>);
    let breaks: [Break; 3] = [
        (
            "truncated recording",
            Box::new(|| {
                let b = std::fs::read(&mcap).unwrap();
                std::fs::write(&mcap, &b[..b.len() / 2]).unwrap();
            }),
        ),
        ("deleted waypoint file", Box::new(|| std::fs::remove_file(&csv).unwrap())),
        (
            "edited CSV",
            Box::new(|| {
                let t = std::fs::read_to_string(&csv).unwrap();
                std::fs::write(&csv, t.replacen('1', "2", 1)).unwrap();
            }),
        ),
    ];
    for (what, break_it) in &breaks {
        restore();
        break_it();
        let out = d.join(format!("m_{}", what.replace(' ', "_")));
        let (code, err) = merge(&[&d.join("s1"), &d.join("s2")], &out);
        assert_eq!(code, Some(2), "{what}: {err}");
        assert!(err.contains("task1_g05.mcap") || err.contains("task1_g06.csv"), "{what}: {err}");
        assert!(!out.join("report/summary.json").exists(), "{what}: nothing written");
        assert!(!out.join("task1_g05.mcap").exists(), "{what}: no run file copied");
    }
    restore();
    let (code, err) = merge(&[&d.join("s1"), &d.join("s2")], &d.join("m"));
    assert_eq!(code, Some(0), "{err}");
}

/// `reach --margin` NaN, infinite or negative was accepted (`margin >= NaN rad`).
#[test]
fn reach_refuses_a_margin_that_is_not_an_angle() {
    for m in ["nan", "inf", "-5"] {
        let o = bin().args(["reach", "--quiet"]).arg(format!("--margin={m}")).output().unwrap();
        let err = stderr_of(&o);
        assert_eq!(o.status.code(), Some(2), "--margin {m}: {err}");
        assert!(err.contains("--margin must be a finite angle"), "{err}");
    }
}

/// A closed stdout (`postgrasp ... | head`): `simulate` printed "internal
/// error" (a print! panic) and `evaluate` "Broken pipe" (exit 1); both now end
/// quietly with exit 0 and their files written.
#[test]
fn a_closed_stdout_ends_quietly() {
    let dir = tempfile::tempdir().unwrap();
    for (args, file) in [
        (vec!["simulate", "--task", "tasks/task1.toml", "--grasp", "5"], "task1_g05.mcap"),
        (vec!["evaluate", "--task", "tasks/task1.toml", "--grasps", "5"], "report/summary.json"),
    ] {
        let out = dir.path().join(args[0]);
        let mut child = StdCommand::new(cargo_bin("postgrasp"))
            .current_dir(repo("."))
            .args(&args)
            .arg("--out")
            .arg(&out)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader goes away before anything is printed
        let status = child.wait().unwrap();
        let mut err = String::new();
        child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
        assert_eq!(status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("internal error") && !err.contains("Broken pipe"), "{args:?}: {err}");
        assert!(out.join(file).exists(), "{args:?}: {file} written");
    }
}

/// Files listed (recursively) under `dir`, as paths relative to it.
fn listing(dir: &Path) -> Vec<String> {
    common::files_under(dir).into_keys().collect()
}

/// A signal after every run has finished (item 11): before the fix `evaluate`
/// exited 130 with a report.md saying "interrupted" beside a summary.json saying
/// `"interrupted": false`, and `simulate` said "nothing was written" beside its
/// complete files. The rule now: the runs decide. Complete results are written
/// whole, every file says not interrupted and the exit is 0; a command that had
/// written nothing yet (`pareto`, `robust`) writes nothing and exits 130. The
/// signal is placed at that instant by `POSTGRASP_TEST_INTERRUPT=runs_done`.
#[test]
fn a_late_signal_leaves_files_and_exit_code_in_agreement() {
    let dir = tempfile::tempdir().unwrap();
    let late = |args: &[&str], out: &Path| {
        bin().args(args).arg("--out").arg(out).env("POSTGRASP_TEST_INTERRUPT", "runs_done").output().unwrap()
    };
    for (name, args) in [
        ("evaluate", &["evaluate", "--task", "tasks/task1.toml", "--grasps", "4,5", "--quiet"][..]),
        ("sweep", &["sweep", "--task", "tasks/task1.toml", "--grasps", "4", "--no-record", "--quiet"][..]),
    ] {
        let out = dir.path().join(name);
        let o = late(args, &out);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr_of(&o));
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("report/summary.json")).unwrap()).unwrap();
        assert_eq!(summary["interrupted"], false, "{name}");
        let md = std::fs::read_to_string(out.join("report/report.md")).unwrap();
        assert!(!md.to_lowercase().contains("interrupted"), "{name}: report.md says interrupted");
        no_tmp(&out);
    }
    let out = dir.path().join("simulate");
    let o = late(&["simulate", "--task", "tasks/task1.toml", "--grasp", "4"], &out);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    assert!(!stderr_of(&o).contains("nothing was written"), "{}", stderr_of(&o));
    assert!(stdout.contains("wrote") && out.join("task1_g04.mcap").is_file(), "{stdout}");
    for (name, args, says) in [
        ("pareto", &["pareto", "--task", "tasks/task1.toml", "--quiet"][..], "no Pareto report written"),
        (
            "robust",
            &[
                "robust",
                "--task",
                "tasks/task1.toml",
                "--grasps",
                "4,5",
                "--samples",
                "2",
                "--vary",
                "object.mass=0.1",
                "--quiet",
            ][..],
            "nothing was written",
        ),
    ] {
        let out = dir.path().join(name);
        let o = late(args, &out);
        assert_eq!(o.status.code(), Some(130), "{name}: {}", stderr_of(&o));
        assert!(stderr_of(&o).contains(says), "{name}: {}", stderr_of(&o));
        let files = listing(&out);
        assert!(files.is_empty(), "{name} wrote {files:?}");
    }
}

/// A signal in the middle of a simulated run stops it at the step loop's next
/// check (every 100 steps), not at its end: `POSTGRASP_TEST_INTERRUPT=mid_simulation`
/// places the signal at the run's middle step, N/2 of the N steps the same run
/// takes uninterrupted, so it stops at the first multiple of 100 from there
/// (task 1 with its lift and place 25 ms longer, so that N/2 is not one).
/// The sweep exits 130 and says none of its one run finished; the run's
/// summary row is `interrupted` with that step count and no figures (they would
/// be of part of the run); it has no recording.
#[test]
fn a_signal_in_the_middle_of_a_simulation_stops_it_within_100_steps() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo("tasks/task1.toml")).unwrap();
    let task = dir.path().join("task1.toml");
    std::fs::write(&task, text.replace("duration = 1.5", "duration = 1.525")).unwrap();
    let args = ["sweep", "--task", task.to_str().unwrap(), "--grasps", "4", "--quiet"];
    let sim_row = |out: &Path| {
        let rows: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("report/sim_summary.json")).unwrap()).unwrap();
        assert_eq!(rows.as_array().unwrap().len(), 1);
        rows[0].clone()
    };
    let whole = dir.path().join("whole");
    let o = bin().args(args).arg("--out").arg(&whole).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
    let n = sim_row(&whole)["steps"].as_u64().unwrap();
    assert!(n > 1000 && (n / 2) % 100 != 0, "{n} steps");
    let out = dir.path().join("stopped");
    let o = bin().args(args).arg("--out").arg(&out).env("POSTGRASP_TEST_INTERRUPT", "mid_simulation").output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr_of(&o));
    assert!(stderr_of(&o).contains("0 of 1 simulated runs finished"), "{}", stderr_of(&o));
    let row = sim_row(&out);
    let expected = (n / 2).div_ceil(100) * 100;
    eprintln!("{n} steps uninterrupted; signalled at step {}, stopped at {}", n / 2, row["steps"]);
    assert_eq!(row["status"], "interrupted");
    assert_eq!(row["steps"].as_u64(), Some(expected), "stopped at the first check from step {}", n / 2);
    // The JSON keeps what a run that never ran has (0, null, no per-joint values), not the
    // figures of the 6400 steps taken.
    for name in ["max_tracking_error", "max_object_error", "replay_max", "replay_rms"] {
        assert_eq!(row[name], 0.0, "{name}");
    }
    assert!(row["final_object_error"].is_null() && row["rms_tau_diff"].as_array().unwrap().is_empty());
    let mut csv = csv::Reader::from_path(out.join("report/sim_summary.csv")).unwrap();
    let head = csv.headers().unwrap().clone();
    let record = csv.records().next().unwrap().unwrap();
    let cell = |name: &str| record.get(head.iter().position(|h| h == name).unwrap()).unwrap().to_string();
    assert_eq!(cell("steps"), expected.to_string());
    assert_eq!(cell("detail"), format!("interrupted after {expected} steps (nothing written)"));
    for name in
        ["max_tracking_error", "max_object_error", "final_object_error", "saturation_steps", "replay_max", "replay_rms"]
    {
        assert_eq!(cell(name), "", "{name}: an interrupted run has no figures");
    }
    assert!(whole.join("task1_g04.mcap").is_file() && !out.join("task1_g04.mcap").exists());
    no_tmp(&out);
}

/// Send SIGINT to `child` once `ready` holds (polled for at most 120 s) and
/// `delay` later; the exit code, stderr and seconds from the signal to the exit.
fn signal_when(
    mut child: std::process::Child,
    ready: impl Fn() -> bool,
    delay: Duration,
) -> (Option<i32>, String, f64) {
    let start = Instant::now();
    while !ready() {
        assert!(child.try_wait().unwrap().is_none(), "the command ended before it was interrupted");
        assert!(start.elapsed() < Duration::from_secs(120), "never ready");
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(delay);
    assert!(child.try_wait().unwrap().is_none(), "the command ended before it was interrupted");
    assert!(StdCommand::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let sent = Instant::now();
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    (status.code(), err, sent.elapsed().as_secs_f64())
}

/// Ctrl-C with 4.66 M dense candidates (item 12): `pareto` took 4.1-4.9 s and
/// `robust` 24-36 s to stop, making the candidates and then passing each of the
/// rest through the geometry checks; now the making asks every 4096 candidates
/// and the parallel evaluation stops at the first after the signal. Signalled
/// while the candidates are made, and in the evaluation.
#[test]
fn millions_of_candidates_stop_within_a_second() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("fine.toml");
    let urdf = repo("urdf/baxter.urdf");
    let text = std::fs::read_to_string(repo("scenes/paper.toml"))
        .unwrap()
        .replace("../urdf/baxter.urdf", &urdf.display().to_string())
        .replace("spacing = 0.01 ", "spacing = 1e-6 ");
    std::fs::write(&scene, text).unwrap();
    let task = repo("tasks/task1.toml");
    for (name, extra) in [("pareto", &[][..]), ("robust", &["--samples", "2", "--vary", "object.mass=0.1"][..])] {
        for (phase, in_evaluation) in [("making the candidates", false), ("evaluating them", true)] {
            let out = dir.path().join(format!("{name}_{in_evaluation}"));
            let child = StdCommand::new(cargo_bin("postgrasp"))
                .arg(name)
                .args(extra)
                .arg("--scene")
                .arg(&scene)
                .arg("--task")
                .arg(&task)
                .args(["--grasps", "dense", "--allow-large", "--quiet", "--out"])
                .arg(&out)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            let started = Instant::now();
            let (code, err, t) = if in_evaluation {
                // The output folder is made once the candidates are.
                signal_when(child, || out.join("report").is_dir(), Duration::from_millis(500))
            } else {
                signal_when(child, || started.elapsed() > Duration::from_millis(300), Duration::ZERO)
            };
            assert_eq!(code, Some(130), "{name} ({phase}): {err}");
            assert!(!err.contains("panicked"), "{err}");
            assert!(t < 1.5, "{name} took {t:.2} s to stop while {phase}");
            if out.exists() {
                assert!(listing(&out).is_empty(), "{name} wrote {:?}", listing(&out));
            }
            eprintln!("{name}, signalled while {phase}: stopped in {t:.2} s");
        }
    }
}

/// `reach --allow-large --span 10 --step 0.001` (400 M positions) allocated
/// 10.5 GB up front (item 13); the grid is streamed: a few MB, and Ctrl-C stops it.
#[cfg(target_os = "linux")]
#[test]
fn a_huge_reach_grid_is_streamed() {
    let child = StdCommand::new(cargo_bin("postgrasp"))
        .args(["reach", "--allow-large", "--span", "10", "--step", "0.001"])
        .current_dir(repo(""))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    let started = Instant::now();
    let peak = std::cell::Cell::new(0u64);
    let (code, err, t) = signal_when(
        child,
        || {
            let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
            let kb = status
                .lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
                .unwrap_or(0);
            peak.set(kb);
            started.elapsed() > Duration::from_secs(2)
        },
        Duration::ZERO,
    );
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("reach interrupted") && err.contains("of 400040001 positions"), "{err}");
    assert!(t < 1.5, "{t} s to stop");
    assert!(peak.get() > 0 && peak.get() < 200_000, "peak resident {} kB after 2 s", peak.get());
}
