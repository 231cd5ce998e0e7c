//! `postgrasp dynamics` through the real binary: Pinocchio's states in, the
//! output columns compared with Pinocchio's values (tests/fixtures), with and
//! without the payload flags; bad CSVs give an error naming row and column.

mod common;

use std::collections::HashMap;

use assert_cmd::Command;
use common::*;
use serde_json::Value;

fn run(args: &[&str], input: &std::path::Path, output: &std::path::Path) -> std::process::Output {
    Command::cargo_bin("postgrasp")
        .unwrap()
        .current_dir(repo("."))
        .arg("dynamics")
        .args(args)
        .arg("--input")
        .arg(input)
        .arg("--output")
        .arg(output)
        .output()
        .unwrap()
}

/// Run `dynamics` on every case of a Pinocchio fixture (`arm`: its joints and
/// cases) with `chain_args`, and compare every output column with Pinocchio's.
fn round_trip(fixture: &Value, arm: &Value, chain_args: &[&str]) {
    let joints: Vec<&str> = arm["joints"].as_array().unwrap().iter().map(|j| j.as_str().unwrap()).collect();
    let n = joints.len();
    let p = &fixture["payload"];
    let csv3 = |v: &Value| json_f64s(v).iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",");
    let dir = tempfile::tempdir().unwrap();
    for (with_payload, gravity) in [(false, true), (true, true), (false, false), (true, false)] {
        let cases: Vec<&Value> = arm["cases"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["payload"].as_bool() == Some(with_payload) && c["gravity"].as_bool() == Some(gravity))
            .collect();
        assert!(!cases.is_empty());
        let mut header: Vec<String> = vec!["label".into()];
        for pre in ["q_", "v_", "a_"] {
            header.extend(joints.iter().map(|j| format!("{pre}{j}")));
        }
        header.extend(["ux", "uy", "uz", "wx", "wy", "wz"].map(String::from));
        let mut text = header.join(",") + "\n";
        for (k, c) in cases.iter().enumerate() {
            let row: Vec<String> = std::iter::once(format!("case{k}"))
                .chain(["q", "v", "a", "u"].iter().flat_map(|key| json_f64s(&c[*key])).map(|x| format!("{x:e}")))
                .collect();
            text += &(row.join(",") + "\n");
        }
        let input = dir.path().join("states.csv");
        let output = dir.path().join("dyn.csv");
        std::fs::write(&input, text).unwrap();
        let mut args: Vec<&str> = chain_args.to_vec();
        args.extend(["--gravity", if gravity { "on" } else { "off" }]);
        let (mass, size, xyz, rpy) = (p["mass"].to_string(), csv3(&p["size"]), csv3(&p["xyz"]), csv3(&p["rpy"]));
        if with_payload {
            args.extend([
                "--payload-mass",
                &mass,
                "--payload-box",
                &size,
                "--payload-xyz",
                &xyz,
                "--payload-rpy",
                &rpy,
            ]);
        }
        let out = run(&args, &input, &output);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let mut rd = csv::Reader::from_path(&output).unwrap();
        let head: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
        assert_eq!(&head[..header.len()], &header[..], "input columns come first");
        let col: HashMap<&str, usize> = head.iter().enumerate().map(|(i, h)| (h.as_str(), i)).collect();
        let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
        assert_eq!(rows.len(), cases.len());
        let what = format!("{chain_args:?} payload {with_payload} gravity {gravity}");
        for (k, (row, c)) in rows.iter().zip(&cases).enumerate() {
            let get = |name: &str| -> f64 { row[col[name]].parse().unwrap() };
            assert_eq!(&row[0], format!("case{k}"), "label passed through");
            let tau: Vec<f64> = joints.iter().map(|j| get(&format!("tau_{j}"))).collect();
            assert!(rel_err(&tau, &json_f64s(&c["tau"])) <= 1e-9, "{what}: tau");
            let g: Vec<f64> = joints.iter().map(|j| get(&format!("g_{j}"))).collect();
            assert!(rel_err(&g, &json_f64s(&c["g"])) <= 1e-9, "{what}: g");
            let m: Vec<f64> =
                (0..n).flat_map(|r| (0..n).map(move |cc| (r, cc))).map(|(r, cc)| get(&format!("M_{r}_{cc}"))).collect();
            assert!(rel_err(&m, &json_f64s(&c["M"])) <= 1e-9, "{what}: M");
            let jac: Vec<f64> =
                (0..6).flat_map(|r| (0..n).map(move |cc| (r, cc))).map(|(r, cc)| get(&format!("J_{r}_{cc}"))).collect();
            assert!(rel_err(&jac, &json_f64s(&c["J"]["local_world_aligned"])) <= 1e-9, "{what}: J");
            assert!(rel_err(&[get("x"), get("y"), get("z")], &json_f64s(&c["position"])) <= 1e-9, "{what}: position");
            // Quaternion: unit, w >= 0, and the same rotation as Pinocchio's matrix.
            let (qx, qy, qz, qw) = (get("qx"), get("qy"), get("qz"), get("qw"));
            assert!(qw >= 0.0 && ((qx * qx + qy * qy + qz * qz + qw * qw) - 1.0).abs() < 1e-12);
            let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(qw, qx, qy, qz))
                .to_rotation_matrix();
            assert!(
                rel_err(rot.matrix().transpose().as_slice(), &json_f64s(&c["rotation"])) <= 1e-9,
                "{what}: rotation"
            );
            assert!(rel_err(&[get("tov_a2")], &[c["tov_a2"].as_f64().unwrap()]) <= 1e-9, "{what}: a²");
            assert!(rel_err(&[get("effective_mass")], &[c["effective_mass"].as_f64().unwrap()]) <= 1e-9, "{what}: m_e");
            let effort: f64 = json_f64s(&c["tau"]).iter().map(|t| t * t).sum();
            assert!(rel_err(&[get("effort")], &[effort]) <= 1e-9, "{what}: effort");
        }
    }
}

fn fixture(name: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(repo(&format!("tests/fixtures/pinocchio_{name}.json"))).unwrap())
        .unwrap()
}

#[test]
fn dynamics_round_trip_matches_pinocchio() {
    let f = fixture("baxter");
    round_trip(&f, &f["arms"]["left"], &["--urdf", "urdf/baxter.urdf", "--arm", "left"]);
    round_trip(&f, &f["arms"]["right"], &["--urdf", "urdf/baxter.urdf", "--base", "base", "--tip", "right_gripper"]);
}

/// The makers' Panda and UR5 files as published, and postgrasp's own, through
/// `dynamics --urdf U --base LINK --tip FRAME`, against Pinocchio on the makers' files.
#[test]
fn panda_and_ur5_match_pinocchio() {
    let panda = fixture("panda");
    for urdf in ["tests/fixtures/reference/panda_description/urdf/panda.urdf", "urdf/panda.urdf"] {
        round_trip(&panda, &panda, &["--urdf", urdf, "--base", "panda_link0", "--tip", "panda_hand_tcp"]);
    }
    let ur5 = fixture("ur5");
    for urdf in ["tests/fixtures/reference/ur_description/urdf/ur5_robot.urdf", "urdf/ur5.urdf"] {
        round_trip(&ur5, &ur5, &["--urdf", urdf, "--base", "world", "--tip", "tool0"]);
    }
    // --base defaults to the URDF's root (world for the UR5).
    round_trip(&ur5, &ur5, &["--urdf", "urdf/ur5.urdf", "--tip", "tool0"]);
}

/// Chain errors name the links: a tip not below the base, an unknown frame, no moving joint;
/// --tip is required on a URDF other than the default one; --arm and --tip contradict.
#[test]
fn dynamics_chain_errors_name_the_links() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "q_a\n0\n").unwrap();
    let panda = "urdf/panda.urdf";
    for (args, expect) in [
        (
            vec!["--urdf", panda, "--base", "panda_link5", "--tip", "panda_link2"],
            vec!["panda_link5", "panda_link2", "not an ancestor"],
        ),
        (vec!["--urdf", panda, "--tip", "panda_nothing"], vec!["panda_nothing", "no link or frame"]),
        (vec!["--urdf", panda, "--base", "panda_link8", "--tip", "panda_hand_tcp"], vec!["no moving joint"]),
        (vec!["--urdf", panda], vec!["--tip FRAME is needed"]),
        (vec!["--arm", "left", "--base", "base"], vec!["--arm sets the base"]),
        (vec!["--arm", "left", "--tip", "left_hand"], vec!["cannot be used with"]),
    ] {
        let out = run(&args, &input, &dir.path().join("out.csv"));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        for e in expect {
            assert!(err.contains(e), "{args:?}: lacks '{e}': {err}");
        }
        assert!(!dir.path().join("out.csv").exists());
    }
}

#[test]
fn dynamics_bad_csv_names_row_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let joints = ["left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"];
    let header: Vec<String> =
        ["q_", "v_", "a_"].iter().flat_map(|p| joints.iter().map(move |j| format!("{p}{j}"))).collect();
    let good = vec!["0.1"; 21].join(",");
    let mut bad_cell = vec!["0.1"; 21];
    bad_cell[9] = "abc";
    let cases = [
        (
            format!("{}\n{good}\n{}\n", header.join(","), bad_cell.join(",")),
            vec!["row 3", "column 'v_left_e0'", "'abc'"],
        ),
        (
            format!("{}\n{good}\n", header.join(",").replace("q_left_w2", "q_left_w9")),
            vec!["column 'q_left_w9'", "names no joint"],
        ),
        (format!("{}\n{good}\n", header[1..].join(",")), vec!["missing column 'q_left_s0'"]),
        (format!("{},ux,uy\n{good},1,0\n", header.join(",")), vec!["missing uz,wx,wy,wz"]),
        (
            format!("{}\n{}\n", header.join(","), good.replacen("0.1", "nan", 1)),
            vec!["row 2", "q_left_s0", "not a finite number"],
        ),
    ];
    for (text, expect) in cases {
        let input = dir.path().join("in.csv");
        let output = dir.path().join("out.csv");
        std::fs::write(&input, &text).unwrap();
        let out = run(&[], &input, &output);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(!stderr.contains("panicked"));
        for e in expect {
            assert!(stderr.contains(e), "lacks '{e}': {stderr}");
        }
        assert!(stderr.contains("in.csv"), "names the file: {stderr}");
        assert!(!output.exists());
    }
    // Contradictory flags.
    let input = dir.path().join("in.csv");
    let out = run(&["--payload-mass", "0.4"], &input, &dir.path().join("o.csv"));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--payload-box"));
    // An output directory that does not exist.
    std::fs::write(&input, format!("{}\n{good}\n", header.join(","))).unwrap();
    let out = run(&[], &input, &dir.path().join("no/such/dir/o.csv"));
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("no/such/dir/o.csv") && !stderr.contains("panicked"), "{stderr}");
}
