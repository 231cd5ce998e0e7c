//! A robot as its maker ships it: a tool frame beyond the URDF's flange
//! (`[robot] tool_offset`, `dynamics --tool-offset`) and a hand the URDF lacks
//! (`[gripper] mass`, `com`, `inertia`), each against the same thing written
//! into the URDF as a fixed link (merged by the chain, not placed by the offset code).

mod common;

use common::{bin, repo, rewritten_scene as scene};
use serde_json::Value;
use std::path::Path;

/// `evaluate` of task 1, grasps 1, 5 and 9, on a scene: its summary's runs.
fn evaluate(scene: &Path, out: &Path) -> Vec<Value> {
    evaluate_with(scene, out, &["--grasps", "1,5,9"])
}

/// `evaluate` of task 1 with `args` on a scene: its summary's runs.
fn evaluate_with(scene: &Path, out: &Path, args: &[&str]) -> Vec<Value> {
    let o = bin()
        .args(["evaluate", "--task", "tasks/task1.toml", "--quiet", "--scene"])
        .arg(scene)
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(out.join("report/summary.json")).unwrap()).unwrap();
    v["runs"].as_array().unwrap().clone()
}

/// The runs' statuses equal and their metrics within `tol` relative.
fn same_runs(a: &[Value], b: &[Value], tol: f64) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x["status"], y["status"], "grasp {}", x["grasp"]);
        assert_eq!(x["status"], "ok", "grasp {}", x["grasp"]);
        for k in ["h_tov", "h_tme", "h_tem"] {
            let (p, q) = (x["metrics"][k].as_f64().unwrap(), y["metrics"][k].as_f64().unwrap());
            assert!((p - q).abs() <= tol * p.abs().max(q.abs()), "grasp {} {k}: {p} vs {q}", x["grasp"]);
        }
    }
}

/// The UR5's tool frame given as `wrist_3_link` plus an offset that turns and
/// moves it (the URDF's `tool0` and `gripper_tcp` joints composed by hand:
/// x turned by -90°, then 0.0823 + 0.15 m along y) gives the shipped scene's
/// metrics, whose tool frame the URDF's fixed joints place.
#[test]
fn a_tool_offset_equals_the_same_frame_written_into_the_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let shipped = scene(dir.path(), "ur5.toml", None, |t| t);
    let offset = scene(dir.path(), "ur5.toml", None, |t| {
        t.replace(
            "tool_frame = \"gripper_tcp\"",
            "tool_frame = \"wrist_3_link\"\ntool_offset = { xyz = [0.0, 0.2323, 0.0], rpy = [-1.57079632679, 0.0, 0.0] }",
        )
    });
    assert_ne!(std::fs::read_to_string(&shipped).unwrap(), std::fs::read_to_string(&offset).unwrap());
    let (a, b) = (evaluate(&shipped, &dir.path().join("a")), evaluate(&offset, &dir.path().join("b")));
    same_runs(&a, &b, 1e-9);
    // The recording's /tf has the offset frame under the URDF's flange link.
    let out = dir.path().join("sim");
    let o = bin()
        .args(["simulate", "--task", "tasks/task1.toml", "--grasp", "5", "--scene"])
        .arg(&offset)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // In its /tf the offset frame hangs below the URDF's wrist_3_link where the URDF's own
    // fixed links put gripper_tcp (wrist_3_link -> tool0 -> gripper_tcp), to 1e-9.
    use foxglove::Decode;
    let bytes = std::fs::read(out.join("task1_g05.mcap")).unwrap();
    let m = mcap::MessageStream::new(&bytes).unwrap().map(Result::unwrap).find(|m| m.channel.topic == "/tf").unwrap();
    let tf = foxglove::messages::FrameTransforms::decode(&m.data[..]).unwrap();
    let find =
        |child: &str| tf.transforms.iter().find(|t| t.child_frame_id == child).unwrap_or_else(|| panic!("no {child}"));
    let pose = |t: &foxglove::messages::FrameTransform| {
        let (p, q) = (t.translation.as_ref().unwrap(), t.rotation.as_ref().unwrap());
        nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(p.x, p.y, p.z),
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
        )
    };
    let (tcp, tool0, gripper_tcp) = (find("tcp"), find("tool0"), find("gripper_tcp"));
    assert_eq!((tcp.parent_frame_id.as_str(), tool0.parent_frame_id.as_str()), ("wrist_3_link", "wrist_3_link"));
    assert_eq!(gripper_tcp.parent_frame_id, "tool0");
    let (got, want) = (pose(tcp), pose(tool0) * pose(gripper_tcp));
    assert!((got.translation.vector - want.translation.vector).norm() < 1e-9, "{got:?} vs {want:?}");
    assert!(got.rotation.angle_to(&want.rotation) < 1e-9, "{got:?} vs {want:?}");
}

/// `dynamics --tool-offset` at the Panda's hand equals `--frame panda_hand_tcp`,
/// the URDF's own frame 0.1034 m along the hand's z: same pose, Jacobian and metrics.
#[test]
fn dynamics_with_a_tool_offset_equals_the_urdf_frame() {
    let dir = tempfile::tempdir().unwrap();
    let joints: Vec<String> = (1..=7).map(|i| format!("panda_joint{i}")).collect();
    let header: Vec<String> =
        ["q_", "v_", "a_"].iter().flat_map(|p| joints.iter().map(move |j| format!("{p}{j}"))).collect();
    let row = ["0.1", "-0.7", "0.2", "-2.2", "0.3", "1.6", "0.7", "0.5", "-0.2", "0.1", "0.3", "0.2", "-0.4", "0.6"];
    let row: Vec<&str> = row.iter().copied().chain(["1.0", "-0.5", "0.2", "0.4", "-1.0", "0.3", "0.8"]).collect();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, format!("{}\n{}\n", header.join(","), row.join(","))).unwrap();
    let run = |args: &[&str], out: &str| -> String {
        let out = dir.path().join(out);
        let o = bin()
            .args(["dynamics", "--urdf", "urdf/panda.urdf", "--base", "panda_link0", "--input"])
            .arg(&input)
            .args(args)
            .arg("--output")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    let urdf = run(&["--tip", "panda_hand_tcp"], "urdf.csv");
    let offset = run(&["--tip", "panda_hand", "--tool-offset", "0,0,0.1034"], "offset.csv");
    let values = |s: &str| -> Vec<f64> { s.lines().nth(1).unwrap().split(',').map(|x| x.parse().unwrap()).collect() };
    assert_eq!(urdf.lines().next(), offset.lines().next());
    let (a, b) = (values(&urdf), values(&offset));
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!((x - y).abs() <= 1e-9 * x.abs().max(1.0), "column {k}: {x} vs {y}");
    }
    let o = bin()
        .args(["dynamics", "--urdf", "urdf/panda.urdf", "--tip", "panda_hand", "--tool-offset", "0,0"])
        .arg("--input")
        .arg(&input)
        .arg("--output")
        .arg(dir.path().join("bad.csv"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("X,Y,Z or X,Y,Z,ROLL,PITCH,YAW"));
}

/// A hand the URDF lacks, given as `[gripper] mass`, `com` and `inertia` (off
/// the tool axis, with products of inertia), gives the metrics of the same
/// hand written into the URDF as a link fixed to the tool frame; without
/// `inertia` the default is a uniform box of the palm's size.
#[test]
fn a_hand_in_the_scene_equals_the_same_hand_in_the_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let (mass, com, i) = (0.73, [0.004, -0.006, -0.05], [0.0021, 0.0017, 0.0012, 0.0001, -0.0002, 0.00015]);
    let hand = format!(
        "<link name=\"extra_hand\"><inertial><origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/><mass value=\"{mass}\"/>\
         <inertia ixx=\"{}\" iyy=\"{}\" izz=\"{}\" ixy=\"{}\" ixz=\"{}\" iyz=\"{}\"/></inertial></link>\n\
         <joint name=\"extra_hand_joint\" type=\"fixed\"><parent link=\"panda_hand_tcp\"/><child link=\"extra_hand\"/></joint>\n</robot>",
        com[0], com[1], com[2], i[0], i[1], i[2], i[3], i[4], i[5]
    );
    let urdf = std::fs::read_to_string(repo("urdf/panda.urdf")).unwrap().replace("</robot>", &hand);
    let urdf_path = dir.path().join("panda_with_hand.urdf");
    std::fs::write(&urdf_path, urdf).unwrap();
    let in_urdf = scene(dir.path(), "panda.toml", Some(&urdf_path), |t| t);
    let gripper = |extra: &str| {
        let extra = extra.to_string();
        move |t: String| t.replace("[gripper]", &format!("[gripper]\nmass = {mass}\n{extra}"))
    };
    let in_scene = scene(dir.path(), "panda.toml", None, gripper(&format!("com = {com:?}\ninertia = {:?}", i)));
    let (a, b) = (evaluate(&in_urdf, &dir.path().join("a")), evaluate(&in_scene, &dir.path().join("b")));
    same_runs(&a, &b, 1e-9);
    let bare = evaluate(&scene(dir.path(), "panda.toml", None, |t| t), &dir.path().join("c"));
    let (tme_bare, tme_hand) =
        (bare[0]["metrics"]["h_tme"].as_f64().unwrap(), b[0]["metrics"]["h_tme"].as_f64().unwrap());
    assert!(tme_hand > 1.02 * tme_bare, "the hand adds effort: {tme_hand} vs {tme_bare}");
    // The default inertia: a uniform box of the palm (0.06 x 0.2 x 0.065 m), m (b² + c²)/12 and so on.
    let [x, y, z] = [0.06, 0.2, 0.065];
    let boxed = [(y * y + z * z), (x * x + z * z), (x * x + y * y)].map(|s| mass * s / 12.0);
    let explicit = scene(
        dir.path(),
        "panda.toml",
        None,
        gripper(&format!("inertia = [{:e}, {:e}, {:e}, 0.0, 0.0, 0.0]", boxed[0], boxed[1], boxed[2])),
    );
    let default = scene(dir.path(), "panda.toml", None, gripper(""));
    same_runs(&evaluate(&explicit, &dir.path().join("d")), &evaluate(&default, &dir.path().join("e")), 1e-12);
    // Bad values are named.
    for (edit, want) in [
        ("mass = -1.0", "gripper.mass"),
        ("com = [0.0, 0.0, 0.0]", "gripper.mass"),
        ("mass = 0.5\ninertia = [0.001, 0.001, 0.01, 0.0, 0.0, 0.0]", "gripper.inertia"),
    ] {
        let bad = scene(dir.path(), "panda.toml", None, move |t| t.replace("[gripper]", &format!("[gripper]\n{edit}")));
        let o = bin()
            .args(["evaluate", "--task", "tasks/task1.toml", "--scene"])
            .arg(&bad)
            .arg("--out")
            .arg(dir.path().join("bad"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{edit}: {err}");
        assert!(err.contains(want), "{edit}: {err}");
    }
}

/// Issue 26's whole path on an arm as its maker ships it: the xArm7 of
/// tests/fixtures/reference, unedited, its TCP 0.172 m beyond the flange by
/// `tool_offset`, a 0.8 kg hand the URDF lacks by `[gripper] mass`, through
/// `evaluate`, `pareto --grasps dense`, `simulate` (fixed and friction) and
/// `sweep` (friction). The welded simulation (rapier's multibody, the hand's
/// mass on the flange body) and the analytic RNEA (the hand a payload on the
/// tool frame) give the same joint torques, which they do not without the hand
/// in one of them (evaluate's effort grows by more than 2 % with it); the sweep's
/// per-run `grip_agrees` is what the margin and the simulated status say, and
/// at least 90 % agree.
#[test]
fn the_xarm7_as_published_with_a_hand_runs_through_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = repo("tests/fixtures/reference/xarm_description/urdf/xarm7.urdf");
    let bare = common::xarm7_scene(dir.path(), &urdf);
    let text = std::fs::read_to_string(&bare).unwrap();
    let hand = dir.path().join("xarm7_hand.toml");
    std::fs::write(
        &hand,
        text.replace("[gripper]\n", "[gripper]\nmass = 0.8\ncom = [0.0, 0.0, -0.08]\n")
            + "[grasp_space]\nspacing = 0.01\ndepth = 0.03\napproaches = [\"top\", \"+x\", \"-x\", \"+y\", \"-y\"]\nboth_flips = true\n",
    )
    .unwrap();
    let run = |args: &[&str]| -> std::process::Output {
        let o = bin().args(args).arg("--scene").arg(&hand).output().unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        o
    };
    let read = |p: std::path::PathBuf| -> Value { serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap() };
    // evaluate: the hand adds effort on every feasible run.
    let (with, without) =
        (evaluate_with(&hand, &dir.path().join("ev"), &[]), evaluate_with(&bare, &dir.path().join("ev0"), &[]));
    let ok: Vec<usize> = (0..with.len()).filter(|&i| with[i]["status"] == "ok").collect();
    assert!(ok.len() >= 3, "{} of {} ok", ok.len(), with.len());
    for &i in &ok {
        let (a, b) = (with[i]["metrics"]["h_tme"].as_f64().unwrap(), without[i]["metrics"]["h_tme"].as_f64().unwrap());
        assert!(a > 1.02 * b, "grasp {}: effort {a} with the hand, {b} without", i + 1);
    }
    // pareto over the dense set: feasible candidates, a front, and the chosen grasps written back.
    let out = dir.path().join("pa");
    run(&["pareto", "--task", "tasks/task2.toml", "--grasps", "dense", "--quiet", "--out", out.to_str().unwrap()]);
    let p = read(out.join("report/pareto_task2.json"));
    let feasible = p["feasible_count"].as_u64().unwrap();
    assert!(feasible >= 10 && p["front"].as_array().is_some_and(|f| !f.is_empty()), "{feasible} feasible");
    // simulate, welded: rapier's torques are the analytic ones to 1e-2 relative RMS on every joint.
    let out = dir.path().join("sf");
    run(&[
        "sweep",
        "--task",
        "tasks/task1.toml",
        "--grasps",
        "4",
        "--grasp-model",
        "fixed",
        "--no-record",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    let s = &read(out.join("report/sim_summary.json"))[0];
    assert_eq!(s["status"], "ok", "{s}");
    for (j, r) in s["rel_rms_tau_diff"].as_array().unwrap().iter().enumerate() {
        assert!(r.as_f64().unwrap() < 1e-2, "joint {}: relative RMS {r}", j + 1);
    }
    let o = run(&["simulate", "--task", "tasks/task1.toml", "--grasp", "4", "--grasp-model", "fixed", "--no-record"]);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let row = text.lines().find(|l| l.trim_start().starts_with("task1")).unwrap_or_else(|| panic!("{text}"));
    assert!(row.ends_with(" ok"), "{text}");
    // simulate, friction: the one run compared with its margin.
    let o = run(&["simulate", "--task", "tasks/task1.toml", "--grasp", "4", "--no-record"]);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(text.contains("Grip margin against the friction simulation: 1 of 1 comparable runs agree"), "{text}");
    // sweep, friction: every run's grip_agrees is the margin's prediction against its status.
    let out = dir.path().join("sw");
    run(&["sweep", "--no-record", "--quiet", "--out", out.to_str().unwrap()]);
    let runs = read(out.join("report/sim_summary.json"));
    let (mut comparable, mut agree) = (0, 0);
    for r in runs.as_array().unwrap() {
        let margin = r["grip_margin"].as_f64();
        let held = match r["status"].as_str().unwrap() {
            "ok" | "misplaced" => Some(true),
            "slipped" | "dropped" => Some(false),
            _ => None,
        };
        let expected = match (margin, held) {
            (Some(m), Some(h)) if r["saturation_steps"] == 0 && !(0.8..1.2).contains(&m) => Some(h == (m >= 1.2)),
            _ => None,
        };
        assert_eq!(r["grip_agrees"].as_bool(), expected, "{r}");
        comparable += usize::from(expected.is_some());
        agree += usize::from(expected == Some(true));
    }
    assert!(comparable >= 10 && agree * 10 >= comparable * 9, "{agree} of {comparable} agree");
}
