//! Any serial arm from its maker's URDF (issue 13): postgrasp's urdf/panda.urdf
//! and urdf/ur5.urdf reproduce the makers' files (FK of every body, the tool
//! frames, M, τ with damping, J, limits) to 1e-12 on random states, and the
//! makers' files load as they are published (massless frame links, mesh
//! geometry, `<gazebo>`, `<transmission>`, a `world` root, mimic fingers).

mod common;

use common::repo;
use postgrasp::dynamics::{crba, rnea};
use postgrasp::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use postgrasp::model::{Chain, ChainOptions, Geometry, JointKind, RobotTree};
use postgrasp::Data;
use proptest::prelude::*;

const TOL: f64 = 1e-12;

struct Robot {
    ours: &'static str,
    reference: &'static str,
    base: &'static str,
    tips: &'static [&'static str],
    frames: &'static [&'static str],
}

const PANDA: Robot = Robot {
    ours: "urdf/panda.urdf",
    reference: "tests/fixtures/reference/panda_description/urdf/panda.urdf",
    base: "panda_link0",
    tips: &["panda_hand_tcp", "panda_link8", "panda_link7"],
    frames: &["panda_hand", "panda_link8", "panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"],
};

const UR5: Robot = Robot {
    ours: "urdf/ur5.urdf",
    reference: "tests/fixtures/reference/ur_description/urdf/ur5_robot.urdf",
    base: "world",
    tips: &["tool0", "ee_link", "wrist_3_link"],
    frames: &["tool0", "ee_link", "base", "base_link"],
};

fn trees(r: &Robot) -> (RobotTree, RobotTree) {
    (RobotTree::from_file(repo(r.ours)).unwrap(), RobotTree::from_file(repo(r.reference)).unwrap())
}

fn state(n: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (
        prop::collection::vec(-2.5..2.5f64, n),
        prop::collection::vec(-2.0..2.0f64, n),
        prop::collection::vec(-5.0..5.0f64, n),
    )
}

fn equal_dynamics(r: &Robot, q: &[f64], v: &[f64], a: &[f64]) -> Result<(), TestCaseError> {
    let (ours, reference) = trees(r);
    for tip in r.tips {
        let c1 = Chain::new(&ours, r.base, tip, &ChainOptions::default()).unwrap().with_joint_damping(true);
        let c2 = Chain::new(&reference, r.base, tip, &ChainOptions::default()).unwrap().with_joint_damping(true);
        prop_assert_eq!(c1.joint_names(), c2.joint_names());
        let n = c1.nv();
        let (q, v, a) = (&q[..n], &v[..n], &a[..n]);
        let (mut d1, mut d2) = (Data::new(&c1), Data::new(&c2));
        let x1 = forward_kinematics(&c1, &mut d1, q).to_vec();
        let x2 = forward_kinematics(&c2, &mut d2, q).to_vec();
        for (i, (a1, a2)) in x1.iter().zip(&x2).enumerate() {
            prop_assert!((a1.to_homogeneous() - a2.to_homogeneous()).amax() <= TOL, "{tip}: body {i}");
        }
        for f in r.frames.iter().chain(std::iter::once(tip)) {
            let p1 = frame_placement(&c1, &mut d1, q, c1.frame_id(f).unwrap());
            let p2 = frame_placement(&c2, &mut d2, q, c2.frame_id(f).unwrap());
            prop_assert!((p1.to_homogeneous() - p2.to_homogeneous()).amax() <= TOL, "{tip}: frame {f}");
        }
        let e = (crba(&c1, &mut d1, q) - crba(&c2, &mut d2, q)).amax();
        prop_assert!(e <= TOL, "{tip}: M differs by {e:e}");
        let e = (rnea(&c1, &mut d1, q, v, a) - rnea(&c2, &mut d2, q, v, a)).amax();
        prop_assert!(e <= 10.0 * TOL, "{tip}: tau differs by {e:e}");
        let (t1, t2) = (c1.frame_id(tip).unwrap(), c2.frame_id(tip).unwrap());
        for rf in [ReferenceFrame::LocalWorldAligned, ReferenceFrame::Local, ReferenceFrame::World] {
            let j1 = frame_jacobian(&c1, &mut d1, q, t1, rf).clone();
            let j2 = frame_jacobian(&c2, &mut d2, q, t2, rf).clone();
            prop_assert!((j1 - j2).amax() <= TOL, "{tip}: J {rf:?} differs");
        }
        for (b1, b2) in c1.bodies.iter().zip(&c2.bodies) {
            prop_assert_eq!(b1.limit, b2.limit, "{}", &b1.joint_name);
            prop_assert_eq!(b1.damping, b2.damping, "{}", &b1.joint_name);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn panda_urdf_equals_the_makers((q, v, a) in state(7)) {
        equal_dynamics(&PANDA, &q, &v, &a)?;
    }

    #[test]
    fn ur5_urdf_equals_the_makers((q, v, a) in state(6)) {
        equal_dynamics(&UR5, &q, &v, &a)?;
    }
}

/// The makers' files as published: every form they use loads.
#[test]
fn makers_urdfs_load_as_published() {
    let (_, panda) = trees(&PANDA);
    // Massless frame links written as <inertial> with mass 0 and zero inertia.
    for l in ["panda_link8", "panda_hand_tcp"] {
        assert_eq!(panda.links[panda.link_id(l).unwrap()].inertia.mass, 0.0, "{l}");
    }
    // Mesh geometry kept by name, never opened (the files are not here).
    let link0 = &panda.links[panda.link_id("panda_link0").unwrap()];
    assert!(
        matches!(&link0.visuals[0].geometry, Geometry::Mesh { filename, .. } if filename.starts_with("package://"))
    );
    // The fingers: prismatic, the second mimicking the first; off the arm's path they are locked at 0.
    let f2 = &panda.joints[panda.joint_id("panda_finger_joint2").unwrap()];
    assert_eq!(f2.kind, JointKind::Prismatic);
    assert_eq!(f2.mimic, Some(("panda_finger_joint1".to_string(), 1.0, 0.0)));
    let arm = Chain::new(&panda, "panda_link0", "panda_hand_tcp", &ChainOptions::default()).unwrap();
    assert_eq!(arm.nv(), 7);
    assert!(arm.bodies[6].links.contains(&"panda_leftfinger".to_string()), "fingers merged into the last body");

    let (_, ur5) = trees(&UR5);
    // A `world` root with a fixed joint; <gazebo> and <transmission> are ignored.
    assert_eq!(ur5.links[ur5.root].name, "world");
    let arm = Chain::new(&ur5, "world", "tool0", &ChainOptions::default()).unwrap();
    assert_eq!(arm.nv(), 6, "6 DOF: no redundancy");
    assert!(ur5.link_id("ee_link").is_some() && ur5.link_id("base").is_some());
    // Panda's <safety_controller> and <dynamics K="..."> attributes are ignored; damping is read.
    let j1 = &panda.joints[panda.joint_id("panda_joint1").unwrap()];
    assert_eq!(j1.damping, 0.003);
}

/// A finger chain through a prismatic joint: the finger's coordinate is its slide (m).
#[test]
fn prismatic_joint_on_the_path_is_a_coordinate() {
    let (ours, _) = trees(&PANDA);
    let c = Chain::new(&ours, "panda_link0", "panda_leftfinger", &ChainOptions::default()).unwrap();
    assert_eq!(c.nv(), 8);
    assert_eq!(c.bodies[7].kind, JointKind::Prismatic);
    assert_eq!((c.bodies[7].limit.lower, c.bodies[7].limit.upper), (0.0, 0.04));
    let mut d = Data::new(&c);
    let mut q = vec![0.1, -0.3, 0.2, -1.8, 0.1, 1.6, 0.7, 0.0];
    let finger = c.frame_id("panda_leftfinger").unwrap();
    let p0 = frame_placement(&c, &mut d, &q, finger);
    q[7] = 0.03;
    let p1 = frame_placement(&c, &mut d, &q, finger);
    // The finger slides 3 cm along the hand's y axis, without turning.
    let hand = c.frame_id("panda_hand").unwrap();
    let y_hand = frame_placement(&c, &mut d, &q, hand).rotation * nalgebra::Vector3::y();
    assert!(((p1.translation.vector - p0.translation.vector) - y_hand * 0.03).norm() < 1e-15);
    assert!((p1.rotation.matrix() - p0.rotation.matrix()).amax() < 1e-15);
}

/// Arms of fewer than 6 joints: poses they cannot reach are `ik_failed`, never a crash.
#[test]
fn short_arm_cannot_reach_is_a_status() {
    let (ours, _) = trees(&UR5);
    let chain = Chain::new(&ours, "world", "forearm_link", &ChainOptions::default()).unwrap();
    assert_eq!(chain.nv(), 3);
    let mut d = Data::new(&chain);
    let frame = chain.frame_id("forearm_link").unwrap();
    let target = postgrasp::spatial::pose_from_xyz_rpy([0.3, 0.2, 0.4], [0.3, 0.2, 0.1]);
    let s = postgrasp::kinematics::ik::solve_pose(&chain, &mut d, frame, &target, &[0.0; 3], &[0.0; 3], 200);
    assert!(!s.converged && s.position_error.is_finite());
}

/// The finger chain panda_link0 -> panda_leftfinger (7 revolute joints and a
/// prismatic one): the LOCAL_WORLD_ALIGNED Jacobian equals central differences
/// of FK, J̇ equals differences of J, and the power balance d(T + V)/dt = vᵀτ holds.
#[test]
fn prismatic_chain_cross_checks() {
    use nalgebra::{DMatrix, DVector, Vector3};
    let (ours, _) = trees(&PANDA);
    let chain = Chain::new(&ours, "panda_link0", "panda_leftfinger", &ChainOptions::default()).unwrap();
    let n = chain.nv();
    let mut d = Data::new(&chain);
    let frame = chain.frame_id("panda_leftfinger").unwrap();
    let lwa = ReferenceFrame::LocalWorldAligned;
    let q = [0.3, -0.4, 0.2, -1.9, 0.5, 1.4, -0.6, 0.021];
    let v = [0.4, -0.3, 0.5, 0.2, -0.6, 0.3, 0.7, 0.05];
    let a = [1.0, -0.5, 0.3, 0.8, -1.2, 0.4, 0.9, 0.2];
    let h = 1e-6;
    let step = |x: &[f64], dir: &[f64], s: f64| -> Vec<f64> { x.iter().zip(dir).map(|(x, d)| x + s * d).collect() };
    let j = frame_jacobian(&chain, &mut d, &q, frame, lwa).clone();
    for i in 0..n {
        let mut e = vec![0.0; n];
        e[i] = 1.0;
        let xp = frame_placement(&chain, &mut d, &step(&q, &e, h), frame);
        let xm = frame_placement(&chain, &mut d, &step(&q, &e, -h), frame);
        let pdot = (xp.translation.vector - xm.translation.vector) / (2.0 * h);
        let dr = xp.rotation.matrix() * xm.rotation.matrix().transpose();
        let w = Vector3::new(dr[(2, 1)] - dr[(1, 2)], dr[(0, 2)] - dr[(2, 0)], dr[(1, 0)] - dr[(0, 1)]) / (4.0 * h);
        let fd = DVector::from_iterator(6, pdot.iter().chain(w.iter()).copied());
        let col = j.column(i).into_owned();
        assert!((col - fd).amax() < 1e-7, "column {i}");
    }
    let jdot = postgrasp::kinematics::frame_jacobian_time_variation(&chain, &mut d, &q, &v, frame);
    let jp = frame_jacobian(&chain, &mut d, &step(&q, &v, h), frame, lwa).clone();
    let jm = frame_jacobian(&chain, &mut d, &step(&q, &v, -h), frame, lwa).clone();
    assert!((&jdot - (jp - jm) / (2.0 * h)).amax() < 1e-7, "J̇");
    // Power balance along q(t) = q + v t + ½ a t².
    let g = chain.gravity;
    let energy = |d: &mut Data, t: f64| {
        let qt: Vec<f64> = (0..n).map(|i| q[i] + v[i] * t + 0.5 * a[i] * t * t).collect();
        let vt = DVector::from_iterator(n, (0..n).map(|i| v[i] + a[i] * t));
        let m: DMatrix<f64> = crba(&chain, d, &qt).clone();
        let x = forward_kinematics(&chain, d, &qt).to_vec();
        let potential: f64 = chain
            .bodies
            .iter()
            .zip(&x)
            .map(|(b, x)| -b.inertia.mass * g.dot(&(x * nalgebra::Point3::from(b.inertia.com())).coords))
            .sum();
        0.5 * vt.dot(&(m * &vt)) + potential
    };
    let tau = rnea(&chain, &mut d, &q, &v, &a).clone();
    let power = DVector::from_column_slice(&v).dot(&tau);
    let he = 1e-5;
    let de = (energy(&mut d, he) - energy(&mut d, -he)) / (2.0 * he);
    assert!((de - power).abs() <= 1e-6 * power.abs().max(1.0), "dE/dt {de} vs vᵀτ {power}");
}

/// URDF forms as makers write them, each on a small file: a link without
/// `<inertial>`, a joint without `<origin>` (identity) or `<axis>` (x), a
/// `continuous` joint (unbounded), `<ros2_control>` and `<gazebo>` elements, a
/// relative mesh file name that does not exist.
#[test]
fn urdf_forms_as_makers_write_them() {
    let text = r#"<?xml version="1.0"?>
<robot name="forms">
  <link name="world"/>
  <link name="l1"><inertial><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="meshes/l1.stl" scale="0.001 0.001 0.001"/></geometry></visual></link>
  <link name="l2"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tool"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="l1"/></joint>
  <joint name="j1" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/></joint>
  <joint name="j2" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0.2 0 0"/></joint>
  <ros2_control name="forms" type="system"><hardware><plugin>mock_components/GenericSystem</plugin></hardware>
    <joint name="j1"><command_interface name="effort"/></joint></ros2_control>
  <gazebo><plugin filename="libgazebo_ros2_control.so" name="gazebo_ros2_control"/></gazebo>
</robot>"#;
    let tree = RobotTree::from_urdf_str(text, "forms.urdf").unwrap();
    assert_eq!(tree.links[tree.root].name, "world");
    let mount = &tree.joints[tree.joint_id("mount").unwrap()];
    assert_eq!(mount.origin, postgrasp::spatial::Pose::identity(), "a missing <origin> is the identity");
    let j1 = &tree.joints[tree.joint_id("j1").unwrap()];
    assert_eq!(j1.axis.into_inner(), nalgebra::Vector3::x(), "a missing <axis> is (1, 0, 0)");
    assert_eq!(j1.kind, JointKind::Continuous);
    let chain = Chain::new(&tree, "world", "tool", &ChainOptions::default()).unwrap();
    assert_eq!(chain.nv(), 1);
    let limit = chain.bodies[0].limit;
    assert!(limit.lower == f64::NEG_INFINITY && limit.upper == f64::INFINITY, "{limit:?}");
    // Unbounded: no angle is outside its limits, and the margin is infinite.
    assert_eq!(chain.first_violation(postgrasp::model::LimitKind::Position, &[1e6]), None);
    assert_eq!(chain.limit_margin(&[123.0]).0, f64::INFINITY);
    // The tool turns about x at 0.3 m up, 0.2 m out: at q = π/2, (0.2, 0, 0.3) stays (x axis).
    let mut d = Data::new(&chain);
    let p = frame_placement(&chain, &mut d, &[std::f64::consts::FRAC_PI_2], chain.frame_id("tool").unwrap());
    assert!((p.translation.vector - nalgebra::Vector3::new(0.2, 0.0, 0.3)).norm() < 1e-15);
}

/// The pipeline on a 6-joint arm (no redundancy) and on a 3-joint one: the UR5
/// scene runs ok with the null-space term vanishing; cut at the forearm, the
/// poses it cannot reach are `ik_failed`, not a crash.
#[test]
fn six_and_three_joint_arms_in_the_pipeline() {
    use postgrasp::pipeline::{evaluate_run, RunStatus, Setup};
    use postgrasp::planning::{Scene, Task};
    let task = Task::from_file(&repo("tasks/task1.toml")).unwrap();
    let setup = Setup::new(Scene::from_file(&repo("scenes/ur5.toml")).unwrap(), None).unwrap();
    assert_eq!(setup.chain.nv(), 6);
    let r = evaluate_run(&setup, &task, &setup.scene.grasps[4]).unwrap();
    assert_eq!(r.status, RunStatus::Ok);
    let text = std::fs::read_to_string(repo("scenes/ur5.toml")).unwrap();
    let start = text.lines().find(|l| l.starts_with("start = ")).unwrap();
    let short = text
        .replace("tool_frame = \"gripper_tcp\"", "tool_frame = \"forearm_link\"")
        .replace(start, "start = { shoulder_pan_joint = 0.0, shoulder_lift_joint = -1.57, elbow_joint = 1.57 }");
    let scene = Scene::from_toml(&short, "short.toml", Some(repo("scenes"))).unwrap();
    let setup = Setup::new(scene, None).unwrap();
    assert_eq!(setup.chain.nv(), 3);
    let r = evaluate_run(&setup, &task, &setup.scene.grasps[4]).unwrap();
    match &r.status {
        RunStatus::IkFailed(f) => assert_eq!(f.phase, "pregrasp", "{f:?}"),
        other => panic!("a 3-joint arm reached a 6-D pose: {other:?}"),
    }
}
