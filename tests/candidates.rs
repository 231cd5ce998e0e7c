//! Grasp candidate sets (issue 6): the dense set against closed-form geometry,
//! candidate files and their errors, and the feasibility filter's reasons
//! checked against independent evidence.

mod common;

use common::{bin, corpus, paper_setup, repo};
use nalgebra::{Rotation3, Translation3, Vector3};
use postgrasp::pipeline::evaluate_run;
use postgrasp::pipeline::feasibility::{check_grasp_geometry, evaluate_candidate, Rejection, TableClearance};
use postgrasp::planning::load_candidate_file;
use postgrasp::planning::{Grasp, Task};
use postgrasp::spatial::Pose;

/// Every dense candidate: an orthonormal right-handed tool frame whose approach
/// axis is minus the normal of one face, the grasp point `depth` inside that face,
/// centred between the two faces the fingers close on, the finger pads on the face;
/// the count per family is the closed form `floor(2(h_s − w_f/2)/spacing) + 1`.
#[test]
fn dense_candidates_match_the_cuboid_geometry() {
    let setup = paper_setup(None);
    let scene = &setup.scene;
    let (size, gs, wf) = (scene.object.size, &scene.grasp_space, scene.gripper.finger[0]);
    let grasps = scene.dense_grasps();
    let h = size / 2.0;
    // Closed-form count: faces top (z), ±x, ±y; two closing axes each; two flips.
    let per = |s: usize| ((2.0 * (h[s] - wf / 2.0) / gs.spacing + 1e-9).floor() as usize) + 1;
    let expected = 2 * (per(1) + per(0)) + 2 * 2 * (per(2) + per(1)) + 2 * 2 * (per(2) + per(0));
    assert_eq!(grasps.len(), expected);
    for g in &grasps {
        let r = g.object_from_grasp.rotation.matrix();
        assert!((r.transpose() * r - nalgebra::Matrix3::identity()).amax() < 1e-12, "{}", g.label);
        assert!((r.determinant() - 1.0).abs() < 1e-12, "{}", g.label);
        let z = r.column(2).into_owned();
        let y = r.column(1).into_owned();
        // Approach along minus one axis (never from below), closing along another.
        let a = (0..3).find(|&k| z[k].abs() > 0.5).unwrap();
        let c = (0..3).find(|&k| y[k].abs() > 0.5).unwrap();
        assert!(a != c && !(a == 2 && z[2] > 0.0), "{}", g.label);
        let p = g.object_from_grasp.translation.vector;
        assert!((p[a].abs() - (h[a] - gs.depth)).abs() < 1e-12 && p[a] * z[a] < 0.0, "{}: depth", g.label);
        assert!(p[c].abs() < 1e-12, "{}: centred between the pads", g.label);
        let s = 3 - a - c;
        assert!(p[s].abs() <= h[s] - wf / 2.0 + 1e-12, "{}: fingers leave the face", g.label);
        // The width between the pads is the object's size along the closing axis.
        assert!((g.closing_width(&size).unwrap() - size[c]).abs() < 1e-12, "{}", g.label);
        // Pre-grasp: the grasp backed off along the approach by the scene's distance.
        let back = g.object_from_pregrasp.translation.vector - p;
        assert!((back + z * scene.pregrasp_height).amax() < 1e-12, "{}: pre-grasp", g.label);
    }
    // The paper's orientation is in the set: top approach, closing along x, tool y = +x.
    let paper = &scene.grasps[0].object_from_grasp.rotation;
    assert!(grasps.iter().any(|g| (g.object_from_grasp.rotation.matrix() - paper.matrix()).amax() < 1e-12));
}

/// The chord through a box along a tilted closing axis, against its closed form.
#[test]
fn closing_width_of_a_tilted_chord() {
    let size = Vector3::new(0.15, 0.5, 0.2);
    // Tool y tilted by θ about the object z: the chord from the centre hits the x faces at ±0.075/cos θ.
    for deg in [0.0f64, 10.0, 30.0, 60.0] {
        let t = deg.to_radians();
        let pose = Pose::from_parts(
            Translation3::identity(),
            Rotation3::from_euler_angles(0.0, 0.0, t - std::f64::consts::FRAC_PI_2),
        );
        let g = Grasp::new(1, "t".into(), pose, 0.1);
        let expect = (0.15 / t.cos()).min(0.5 / t.sin().max(1e-300));
        assert!((g.closing_width(&size).unwrap() - expect).abs() < 1e-12, "{deg}°");
    }
    let outside = Pose::from_parts(Translation3::new(0.2, 0.0, 0.0), Rotation3::identity());
    assert_eq!(Grasp::new(1, "o".into(), outside, 0.1).closing_width(&size), None);
}

/// A side grasp low on the −y face puts the palm 4 mm into the table (the palm
/// box reaches 0.029 m below a grasp point 0.075 m below the centre, the object's
/// bottom is 0.1 m below it): rejected at the grasp with that reason and depth.
#[test]
fn a_grasp_pushing_the_gripper_into_the_table_is_rejected() {
    let setup = paper_setup(None);
    let geometry = TableClearance::new(&setup);
    let low = setup.scene.dense_grasps().into_iter().find(|g| g.label == "-y close-x+ z=-0.075").unwrap();
    let palm_half = setup.scene.gripper.palm[0] / 2.0;
    let expect = palm_half - (0.1 - 0.075);
    match check_grasp_geometry(&setup, &geometry, &low) {
        Some(Rejection::Table { phase, part, depth, .. }) => {
            assert_eq!((phase.as_str(), part.as_str()), ("grasp", "palm"));
            assert!((depth - expect).abs() < 1e-9, "depth {depth} vs {expect}");
        }
        other => panic!("expected a table rejection, got {other:?}"),
    }
    // One spacing higher the palm clears the table (its bottom 6 mm above the top).
    let higher = setup.scene.dense_grasps().into_iter().find(|g| g.label == "-y close-x+ z=-0.065").unwrap();
    assert!(!matches!(check_grasp_geometry(&setup, &geometry, &higher), Some(Rejection::Table { .. })));
}

/// A grasp across the object's 0.5 m length exceeds the 0.16 m opening; a top grasp
/// 0.19 m deep drives the palm into the object.
#[test]
fn opening_limit_and_palm_in_object() {
    let setup = paper_setup(None);
    let geometry = TableClearance::new(&setup);
    let dense = setup.scene.dense_grasps();
    let long = dense.iter().find(|g| g.label.starts_with("top close-y+")).unwrap();
    assert!(matches!(
        check_grasp_geometry(&setup, &geometry, long),
        Some(Rejection::GripperWidth { width: Some(w), .. }) if (w - 0.5).abs() < 1e-12
    ));
    let mut deep = setup.scene.grasps[4].clone();
    deep.object_from_grasp.translation.vector.z = -0.09;
    match check_grasp_geometry(&setup, &geometry, &deep) {
        Some(Rejection::InObject { part, depth }) => {
            // Palm top face at tool z = palm_center + 0.029 → 0.1 − (−0.09 + 0.1327 − 0.029) inside.
            let expect = 0.1 - (-0.09 + 0.1327 - 0.029);
            assert_eq!(part, "palm");
            assert!((depth - expect).abs() < 1e-9, "{depth} vs {expect}");
        }
        other => panic!("expected the palm in the object, got {other:?}"),
    }
}

/// The torque-limit rejections are exactly the runs whose joint torques,
/// recomputed here by RNEA from the run's own (q, v, a) with the loaded chain,
/// exceed a URDF effort limit; the reported value is that torque.
#[test]
fn torque_rejections_follow_from_rnea() {
    let setup = paper_setup(None);
    let geometry = TableClearance::new(&setup);
    let task = Task::from_file(&repo("tasks/task1.toml")).unwrap();
    let mut rejected = 0;
    for g in &setup.scene.grasps {
        let run = evaluate_run(&setup, &task, g).unwrap();
        let loaded = setup.loaded_chain(g).unwrap();
        let mut d = postgrasp::Data::new(&loaded);
        let mut first = None;
        for (k, w) in run.waypoints.iter().enumerate() {
            let tau = postgrasp::dynamics::rnea(&loaded, &mut d, &w.q, &w.v, &w.a).clone();
            if let Some(i) = (0..7).find(|&i| tau[i].abs() > loaded.bodies[i].limit.effort) {
                first = first.or(Some((k, i, tau[i])));
            }
        }
        let out = evaluate_candidate(&setup, &geometry, &task, g).unwrap();
        match (first, out.rejection) {
            (Some((k, i, t)), Some(Rejection::TorqueLimit { waypoint, joint, value, .. })) => {
                rejected += 1;
                assert_eq!((waypoint, joint.as_str()), (k, loaded.bodies[i].joint_name.as_str()), "grasp {}", g.number);
                assert!((value - t).abs() < 1e-9 * t.abs());
            }
            (None, None) => {}
            (f, r) => panic!("grasp {}: RNEA says {f:?}, the filter says {r:?}", g.number),
        }
    }
    assert_eq!(rejected, 4, "task 1 grasps 1, 2, 9, 10 need more than s1's 50 N·m");
}

/// Ten times faster, task 1 drives a joint past its URDF velocity limit; finite
/// differences of the returned postures confirm the reported speed.
#[test]
fn a_fast_task_is_rejected_at_a_velocity_limit() {
    let setup = paper_setup(None);
    let geometry = TableClearance::new(&setup);
    let text = std::fs::read_to_string(repo("tasks/task1.toml")).unwrap();
    let fast = text
        .replace("duration = 1.5", "duration = 0.15")
        .replace("duration = 3.0", "duration = 0.3")
        .replace("sample_rate = 50.0", "sample_rate = 1000.0");
    let task = Task::from_toml(&fast, "task1_fast", "task1 x10").unwrap();
    let g = &setup.scene.grasps[4];
    let out = evaluate_candidate(&setup, &geometry, &task, g).unwrap();
    let Some(Rejection::VelocityLimit { waypoint, joint, value, limit, .. }) = out.rejection else {
        panic!("expected a velocity rejection, got {:?}", out.rejection);
    };
    assert!(value.abs() > limit);
    let run = evaluate_run(&setup, &task, g).unwrap();
    let i = setup.chain.bodies.iter().position(|b| b.joint_name == joint).unwrap();
    let w = &run.waypoints;
    let k = waypoint.clamp(1, w.len() - 2);
    let fd = (w[k + 1].q[i] - w[k - 1].q[i]) / (w[k + 1].t - w[k - 1].t);
    assert!((fd - w[k].v[i]).abs() <= 1e-3 * w[k].v[i].abs(), "finite difference {fd} vs v {}", w[k].v[i]);
    assert!(fd.abs() > limit * 0.99, "{joint}: finite-difference speed {fd} vs limit {limit}");
}

/// A JSON candidate file: both rotation forms load to the same pose; errors name the entry.
#[test]
fn json_candidate_files() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("c.json");
    let (s, c) = (std::f64::consts::FRAC_1_SQRT_2, 0.0);
    std::fs::write(
        &p,
        format!(
            r#"{{"grasps": [{{"id": "a", "position": [0, 0.1, 0.05], "quaternion": [{s}, {s}, {c}, {c}]}},
                          {{"id": 7, "position": [0, 0.1, 0.05], "rpy": [3.141592653589793, 0, 1.5707963267948966]}}]}}"#
        ),
    )
    .unwrap();
    let g = load_candidate_file(&p, 0.15, &Default::default()).unwrap();
    assert_eq!((g[0].label.as_str(), g[1].label.as_str()), ("a", "7"));
    assert!((g[0].object_from_grasp.rotation.matrix() - g[1].object_from_grasp.rotation.matrix()).amax() < 1e-12);
    for (text, expect) in [
        (
            r#"[{"position": [0, 0, 0], "quaternion": [1, 0, 0, 0]}, {"position": [0, 0, 0], "quaternion": [2, 0, 0, 0]}]"#,
            "grasp 2 (index 1).quaternion",
        ),
        (r#"[{"position": [0, 0, 0], "quaternion": [1, 0, 0, 0], "rpy": [0, 0, 0]}]"#, "exactly one"),
        (r#"[{"position": [0, 0], "quaternion": [1, 0, 0, 0]}]"#, "grasp 1 (index 0)"),
        (r#"{"grasp": []"#, "json"),
    ] {
        std::fs::write(&p, text).unwrap();
        let e = load_candidate_file(&p, 0.15, &Default::default()).unwrap_err().to_string();
        assert!(e.contains(expect) && e.contains("c.json"), "{text}: {e}");
    }
}

/// Every file in tests/corpus/grasps is rejected by the binary with exit 2, a
/// message naming the file, row and field, and no report written.
#[test]
fn bad_candidate_files_exit_2_naming_the_row() {
    let dir = tempfile::tempdir().unwrap();
    let cases = corpus("grasps");
    assert!(cases.len() >= 7);
    for case in cases {
        let path = case.path;
        let out = dir.path().join(path.file_stem().unwrap());
        let o = bin()
            .args(["pareto", "--task", "tasks/task1.toml", "--grasps"])
            .arg(&path)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", path.display());
        assert!(err.contains(&path.display().to_string()), "{}: {err}", path.display());
        for e in &case.expect {
            assert!(err.contains(e.as_str()), "{}: lacks '{e}': {err}", path.display());
        }
        assert!(!out.join("report").exists(), "{}: wrote a report", path.display());
    }
}

/// `scenes/example_candidates.csv` through the binary: each rejection with the
/// closed-form number (the chord 0.15/cos 30°, the palm 0.1 − (−0.09 + 0.1327 − 0.029)
/// inside the object, the palm 0.029 − 0.025 inside the table), the rest feasible.
#[test]
fn example_candidate_file_through_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin()
        .args(["pareto", "--task", "tasks/task2.toml", "--grasps", "scenes/example_candidates.csv", "--quiet", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let par: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report/pareto_task2.json")).unwrap()).unwrap();
    let by_label = |l: &str| par["candidates"].as_array().unwrap().iter().find(|c| c["label"] == l).unwrap().clone();
    for l in ["top_centre", "top_end", "top_wrist_turned"] {
        assert_eq!(by_label(l)["status"], "ok", "{l}");
    }
    let w = by_label("top_tilted_30deg");
    assert_eq!(w["status"], "gripper_width");
    assert!((w["closing_width"].as_f64().unwrap() - 0.15 / 30f64.to_radians().cos()).abs() < 1e-9);
    for (l, status, depth) in
        [("top_too_deep", "in_object", 0.1 - (-0.09 + 0.1327 - 0.029)), ("side_low", "table_collision", 0.029 - 0.025)]
    {
        let c = by_label(l);
        assert_eq!(c["status"], status, "{l}");
        let reason = c["reason"].as_str().unwrap();
        assert!(reason.contains(&format!("{depth:.4} m inside")), "{l}: {reason}");
    }
}

/// Labels name a dense candidate: distinct at any spacing (at 0.2 mm the three
/// decimals they had gave runs of equal labels), and each label's offset is the
/// candidate's position along the face to the printed precision.
#[test]
fn dense_labels_are_distinct_at_fine_spacing() {
    let setup = paper_setup(None);
    let scene = &setup.scene;
    for spacing in [0.01, 2e-4, 7e-6] {
        let gs = postgrasp::planning::GraspSpace { spacing, ..scene.grasp_space.clone() };
        let grasps = gs.candidates(&scene.object.size, scene.gripper.finger[0], scene.pregrasp_height);
        let labels: std::collections::BTreeSet<&str> = grasps.iter().map(|g| g.label.as_str()).collect();
        assert_eq!(labels.len(), grasps.len(), "spacing {spacing}: labels repeat");
        for g in grasps.iter().step_by(97) {
            let (axis, value) = g.label.rsplit_once(' ').unwrap().1.split_once('=').unwrap();
            let k = ["x", "y", "z"].iter().position(|a| *a == axis).unwrap();
            let offset: f64 = value.parse().unwrap();
            let exact = g.object_from_grasp.translation.vector[k];
            assert!((offset - exact).abs() <= spacing / 2.0, "{}: {exact}", g.label);
        }
    }
}
