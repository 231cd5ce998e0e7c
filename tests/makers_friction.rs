//! The friction grasp on makers' arms as published (tests/fixtures/reference):
//! the grip margin's prediction (at least 1.2: it holds; below 0.8: it slips)
//! against the simulated hold or slip, on the UR5 with a hand given in the
//! scene (`tool_offset`, `[gripper] mass`), the Panda with the Franka Hand of
//! its URDF (fingers simulated from its finger links), a light wrist (the
//! UR5's last link made 0.15 kg with a small cylinder's inertia, no hand mass),
//! and the xArm7 as published, whose last link weighs 0.17 kg, with a TCP
//! 0.172 m beyond its flange and no hand mass (where one Gauss-Seidel sweep per
//! solver iteration dropped every friction run: docs/simulation.md); and
//! Baxter's fingers on the shipped can, mug and bottle (curved contacts).

mod common;

use common::{paper_tasks, repo, rewritten_scene, xarm7_scene};
use postgrasp::pipeline::{evaluate_run, Setup};
use postgrasp::planning::Scene;
use postgrasp::sim::GripAgreement;
use postgrasp::sim::{simulate_run, SimOptions, SimStatus};
use rayon::prelude::*;

/// The UR5 as published with a Robotiq 2F-85 given in the scene: its TCP 0.15 m beyond `tool0`, its 0.925 kg.
fn ur5_with_hand(t: String, force: f64) -> String {
    t.replace("tool_frame = \"gripper_tcp\"", "tool_frame = \"tool0\"\ntool_offset = { xyz = [0.0, 0.0, 0.15] }")
        .replace(
            "[gripper]",
            &format!(
            "[gripper]\nmodel = \"friction\"\nforce = {force:?}\nfriction = 0.8\nmass = 0.925\ncom = [0.0, 0.0, -0.09]"
        ),
        )
}

/// Every run of the three tasks: the prediction against the simulation, counted
/// here (not by the report's code, which is checked against these counts).
fn check(name: &str, scene: &std::path::Path) {
    let (agree, comparable, held, lost) = counts(name, scene);
    assert!(held >= 3 && lost >= 3, "{name}: {held} held, {lost} lost");
    assert!(agree * 10 >= comparable * 9, "{name}: {agree} of {comparable} agree");
}

/// [`check`]'s counts: (agree, comparable, held, lost).
fn counts(name: &str, scene: &std::path::Path) -> (usize, usize, usize, usize) {
    let s = Setup::new(Scene::from_file(scene).unwrap(), None).unwrap();
    let tasks = paper_tasks();
    let pairs: Vec<(usize, usize)> = (0..3).flat_map(|t| (0..s.scene.grasps.len()).map(move |g| (t, g))).collect();
    let runs: Vec<_> = pairs
        .par_iter()
        .map(|&(t, g)| {
            let grasp = &s.scene.grasps[g];
            let margin = evaluate_run(&s, &tasks[t], grasp).unwrap().metrics.unwrap().grip_margin.unwrap();
            (margin, simulate_run(&s, &tasks[t], grasp, &SimOptions::default()).unwrap().summary)
        })
        .collect();
    let (mut agree, mut comparable, mut held, mut lost) = (0, 0, 0, 0);
    let mut disagreements = Vec::new();
    for (margin, r) in &runs {
        let sim_holds = match r.status {
            _ if r.saturation_steps > 0 => continue,
            SimStatus::Ok | SimStatus::Misplaced { .. } => true,
            SimStatus::Slipped { .. } | SimStatus::Dropped { .. } => false,
            _ => continue,
        };
        if (0.8..1.2).contains(margin) {
            continue;
        }
        comparable += 1;
        if sim_holds {
            held += 1;
        } else {
            lost += 1;
        }
        if sim_holds == (*margin >= 1.2) {
            agree += 1;
        } else {
            disagreements.push(format!("{} grasp {}: margin {margin:.2}, {}", r.task, r.grasp, r.status.label()));
        }
    }
    eprintln!("{name}: {agree} of {comparable} agree ({held} held, {lost} lost); {disagreements:?}");
    let report = GripAgreement::of(runs.iter().map(|(m, r)| (Some(*m), r))).unwrap();
    assert_eq!((report.agree, report.comparable, report.disagreements.len()), (agree, comparable, disagreements.len()));
    (agree, comparable, held, lost)
}

#[test]
fn the_grip_margin_predicts_the_ur5_with_a_hand_given_in_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = repo("tests/fixtures/reference/ur_description/urdf/ur5_robot.urdf");
    check("UR5", &rewritten_scene(dir.path(), "ur5.toml", Some(&urdf), |t| ur5_with_hand(t, 8.0)));
}

#[test]
fn the_grip_margin_predicts_the_panda_with_the_hand_of_its_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = repo("tests/fixtures/reference/panda_description/urdf/panda.urdf");
    let scene = rewritten_scene(dir.path(), "panda.toml", Some(&urdf), |t| {
        t.replace(
            "[gripper]",
            "[gripper]\nmodel = \"friction\"\nforce = 12.0\nfriction = 0.5\nfinger_links = [\"panda_leftfinger\", \"panda_rightfinger\"]",
        )
    });
    check("Panda", &scene);
}

#[test]
fn the_grip_margin_predicts_an_arm_whose_last_link_weighs_0_15_kg() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo("tests/fixtures/reference/ur_description/urdf/ur5_robot.urdf")).unwrap();
    let wrist = "<mass value=\"0.1879\"/>\n      <origin rpy=\"0 0 0\" xyz=\"0.0 0.0 0.0\"/>\n      <inertia ixx=\"0.0171364731454\" ixy=\"0.0\" ixz=\"0.0\" iyy=\"0.0171364731454\" iyz=\"0.0\" izz=\"0.033822\"/>";
    assert!(text.contains(wrist), "the UR5's wrist_3_link inertial as published");
    // A 0.15 kg cylinder of radius 0.04 m and length 0.04 m: m(3r² + h²)/12 about x and y, m r²/2 about z.
    let light = "<mass value=\"0.15\"/>\n      <origin rpy=\"0 0 0\" xyz=\"0.0 0.0 0.0\"/>\n      <inertia ixx=\"8e-5\" ixy=\"0.0\" ixz=\"0.0\" iyy=\"8e-5\" iyz=\"0.0\" izz=\"1.2e-4\"/>";
    let urdf = dir.path().join("ur5_light_wrist.urdf");
    std::fs::write(&urdf, text.replace(wrist, light)).unwrap();
    let scene = rewritten_scene(dir.path(), "ur5.toml", Some(&urdf), |t| {
        ur5_with_hand(t, 30.0)
            .replace("mass = 0.925\ncom = [0.0, 0.0, -0.09]", "")
            .replace("friction = 0.8", "friction = 0.5")
            .replace("mass = 0.4", "mass = 0.8")
    });
    let s = Setup::new(Scene::from_file(&scene).unwrap(), None).unwrap();
    let tool_body = &s.chain.bodies[s.tool_body];
    assert!((tool_body.inertia.mass - 0.15).abs() < 1e-12, "the last body weighs {} kg", tool_body.inertia.mass);
    check("light wrist", &scene);
}

#[test]
fn the_grip_margin_predicts_the_xarm7_as_published() {
    let dir = tempfile::tempdir().unwrap();
    let scene = xarm7_scene(dir.path(), &repo("tests/fixtures/reference/xarm_description/urdf/xarm7.urdf"));
    let s = Setup::new(Scene::from_file(&scene).unwrap(), None).unwrap();
    let tool_body = &s.chain.bodies[s.tool_body];
    assert!((tool_body.inertia.mass - 0.17).abs() < 1e-12, "the last body weighs {} kg", tool_body.inertia.mass);
    check("xArm7", &scene);
}

/// The shipped can (a cylinder: line contacts), mug and bottle (meshes:
/// contacts on their facets) held by Baxter's fingers by friction, the grip
/// margin's contact taken from the real geometry (`Setup::pad_patch`), at two
/// squeeze forces close to what the model says the grasps need: 1.25 times the
/// most any run needs (every margin at least 1.25: held) and 0.75 times the
/// least (every margin at most 0.75: lost). The prediction against the
/// simulation as for the makers' arms, over both forces.
fn curved(name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let at = |force: f64| {
        rewritten_scene(dir.path(), &format!("{name}.toml"), None, |t| {
            assert!(t.contains("\nforce = 20.0 "), "{name}: the scene's squeeze force");
            t.replace("\nforce = 20.0 ", &format!("\nmodel = \"friction\"\nforce = {force:?} "))
        })
    };
    let s = Setup::new(Scene::from_file(&at(20.0)).unwrap(), None).unwrap();
    let tasks = paper_tasks();
    let needed: Vec<f64> = tasks
        .iter()
        .flat_map(|t| s.scene.grasps.iter().map(move |g| (t, g)))
        .map(|(t, g)| evaluate_run(&s, t, g).unwrap().metrics.unwrap().grip_force_max.unwrap())
        .collect();
    let (least, most) = needed.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    let (mut agree, mut comparable, mut held, mut lost) = (0, 0, 0, 0);
    for force in [1.25 * most, 0.75 * least] {
        let c = counts(&format!("{name} at {force:.2} N"), &at(force));
        agree += c.0;
        comparable += c.1;
        held += c.2;
        lost += c.3;
    }
    eprintln!("{name}: {agree} of {comparable} agree ({held} held, {lost} lost; needed {least:.2}..{most:.2} N)");
    assert!(held >= 3 && lost >= 3, "{name}: {held} held, {lost} lost");
    assert!(agree * 10 >= comparable * 9, "{name}: {agree} of {comparable} agree");
}

#[test]
fn the_grip_margin_predicts_the_can() {
    curved("can");
}

#[test]
fn the_grip_margin_predicts_the_mug() {
    curved("mug");
}

#[test]
fn the_grip_margin_predicts_the_bottle() {
    curved("bottle");
}
