//! A planar two-link arm whose M, g and τ are known in closed form.

mod common;

use nalgebra::Vector3;
use postgrasp::dynamics::{crba, gravity_torques, rnea};
use postgrasp::kinematics::frame_placement;
use postgrasp::model::{Chain, ChainOptions, RobotTree};
use postgrasp::Data;
use proptest::prelude::*;

const L1: f64 = 0.7;
const L2: f64 = 0.45;
const M1: f64 = 2.3;
const M2: f64 = 1.1;
const C1: f64 = 0.31;
const C2: f64 = 0.2;
const I1: f64 = 0.061; // about each CoM, z axis
const I2: f64 = 0.023;
const G: f64 = 9.81;

fn two_link() -> Chain {
    let urdf = format!(
        r#"<robot name="planar">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="{C1} 0 0"/><mass value="{M1}"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="{I1}" iyz="0" izz="{I1}"/></inertial></link>
  <link name="l2"><inertial><origin xyz="{C2} 0 0"/><mass value="{M2}"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="{I2}" iyz="0" izz="{I2}"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="{L1} 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="tip_fixed" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="{L2} 0 0"/></joint>
</robot>"#
    );
    let tree = RobotTree::from_urdf_str(&urdf, "planar.urdf").unwrap();
    // Gravity along −y: the arm moves in the vertical x-y plane.
    Chain::new(&tree, "base", "tip", &ChainOptions::default()).unwrap().with_gravity(Vector3::new(0.0, -G, 0.0))
}

proptest! {
    #[test]
    fn two_link_closed_form(q in prop::array::uniform2(-3.0..3.0f64), v in prop::array::uniform2(-3.0..3.0f64), a in prop::array::uniform2(-5.0..5.0f64)) {
        let chain = two_link();
        let mut d = Data::new(&chain);
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = I1 + I2 + M1 * C1 * C1 + M2 * (L1 * L1 + C2 * C2 + 2.0 * L1 * C2 * c2);
        let m12 = I2 + M2 * (C2 * C2 + L1 * C2 * c2);
        let m22 = I2 + M2 * C2 * C2;
        let m = crba(&chain, &mut d, &q).clone();
        for (got, want) in [(m[(0, 0)], m11), (m[(0, 1)], m12), (m[(1, 0)], m12), (m[(1, 1)], m22)] {
            prop_assert!((got - want).abs() <= 1e-12, "M entry {got} vs {want}");
        }
        let g1 = (M1 * C1 + M2 * L1) * G * q[0].cos() + M2 * C2 * G * (q[0] + q[1]).cos();
        let g2 = M2 * C2 * G * (q[0] + q[1]).cos();
        let g = gravity_torques(&chain, &mut d, &q).clone();
        prop_assert!((g[0] - g1).abs() <= 1e-12 && (g[1] - g2).abs() <= 1e-12, "g {g} vs ({g1}, {g2})");
        let h = M2 * L1 * C2 * s2;
        let tau1 = m11 * a[0] + m12 * a[1] - h * (2.0 * v[0] * v[1] + v[1] * v[1]) + g1;
        let tau2 = m12 * a[0] + m22 * a[1] + h * v[0] * v[0] + g2;
        let tau = rnea(&chain, &mut d, &q, &v, &a).clone();
        prop_assert!((tau[0] - tau1).abs() <= 1e-11 && (tau[1] - tau2).abs() <= 1e-11, "tau {tau} vs ({tau1}, {tau2})");
        let tip = frame_placement(&chain, &mut d, &q, chain.frame_id("tip").unwrap()).translation.vector;
        let want = Vector3::new(L1 * q[0].cos() + L2 * (q[0] + q[1]).cos(), L1 * q[0].sin() + L2 * (q[0] + q[1]).sin(), 0.0);
        prop_assert!((tip - want).norm() <= 1e-14);
    }
}

/// Why the planar arm misses a pose, against its geometry: a point beyond
/// L1 + L2 from the shoulder is out of reach (the bound is that sum); a pose
/// of the arm bent at q2 = 2.0 is reached only with the elbow's limit lifted
/// (here ±0.5 rad); a point within reach turned about x (a planar arm cannot
/// tilt) is not found even then; a pose inside the limits is solved.
#[test]
fn ik_failures_say_whether_out_of_reach_blocked_by_a_limit_or_not_found() {
    use postgrasp::kinematics::ik::{reach_bound, solve_pose_or_diagnose, IkDiagnosis, IkSettings};
    let mut chain = two_link();
    chain.bodies[1].limit.lower = -0.5;
    chain.bodies[1].limit.upper = 0.5;
    let tip = chain.frame_id("tip").unwrap();
    let mut data = Data::new(&chain);
    let (origin, reach) = reach_bound(&chain, tip);
    assert!(origin.norm() < 1e-15 && (reach - (L1 + L2)).abs() < 1e-15, "{origin:?} {reach}");
    let settings = IkSettings::default();
    let q0 = [0.1, 0.1];
    let pose_at = |q: [f64; 2]| {
        let mut free = two_link();
        let f = free.frame_id("tip").unwrap();
        let mut d = Data::new(&free);
        free.gravity = Vector3::zeros();
        frame_placement(&free, &mut d, &q, f)
    };
    let mut far = pose_at([0.3, 0.0]);
    far.translation.vector *= 1.1;
    match solve_pose_or_diagnose(&chain, &mut data, tip, &far, &q0, &q0, &settings) {
        Err((_, IkDiagnosis::OutOfReach { distance, reach })) => {
            assert!((distance - 1.1 * (L1 + L2)).abs() < 1e-12 && (reach - (L1 + L2)).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    let bent = pose_at([0.3, 2.0]);
    assert!(matches!(
        solve_pose_or_diagnose(&chain, &mut data, tip, &bent, &q0, &q0, &settings),
        Err((_, IkDiagnosis::LimitsBlock))
    ));
    let tilted = pose_at([0.3, 0.2]) * nalgebra::Rotation3::from_euler_angles(0.4, 0.0, 0.0);
    assert!(matches!(
        solve_pose_or_diagnose(&chain, &mut data, tip, &tilted, &q0, &q0, &settings),
        Err((_, IkDiagnosis::NotFound))
    ));
    let fine = pose_at([-0.7, 0.4]);
    let s = solve_pose_or_diagnose(&chain, &mut data, tip, &fine, &q0, &q0, &settings).unwrap();
    assert!((s.q[0] + 0.7).abs() < 1e-6 && (s.q[1] - 0.4).abs() < 1e-6, "{:?}", s.q);
}

/// A planar arm of three 0.3 m links, joints within ±2 rad, moving in the x-y plane.
fn three_link() -> Chain {
    let mut s = String::from("<robot name=\"planar3\"><link name=\"l0\"/>");
    for i in 1..=3 {
        s += &format!("<link name=\"l{i}\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>");
        let o = if i == 1 { 0.0 } else { 0.3 };
        s += &format!("<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"{o} 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"1\"/></joint>", i - 1);
    }
    s += "<link name=\"tip\"/><joint name=\"t\" type=\"fixed\"><parent link=\"l3\"/><child link=\"tip\"/><origin xyz=\"0.3 0 0\"/></joint></robot>";
    let tree = RobotTree::from_urdf_str(&s, "planar3.urdf").unwrap();
    Chain::new(&tree, "l0", "tip", &ChainOptions::default()).unwrap()
}

/// A pose the start posture's basin and the configured restarts (8 Halton
/// seeds) miss, built so: the three-link arm folded at (1.88, 1.54, 1.88)
/// rad, started from its mirror image scaled by 0.9 (found by a scan of such
/// pairs). The wider search of `solve_pose_or_diagnose` reaches it: the tool
/// pose by FK to 1e-9 m, inside the limits.
#[test]
fn the_wider_search_reaches_a_pose_the_configured_restarts_miss() {
    use postgrasp::kinematics::ik::{solve_pose_or_diagnose, solve_pose_with_restarts, IkSettings};
    let chain = three_link();
    let tip = chain.frame_id("tip").unwrap();
    let mut data = Data::new(&chain);
    let qt = [1.88, 1.538181818181818, 1.88];
    let target = frame_placement(&chain, &mut data, &qt, tip);
    let q0: Vec<f64> = qt.iter().map(|q| -0.9 * q).collect();
    let settings = IkSettings::default();
    assert_eq!(settings.restarts, 8);
    let configured = solve_pose_with_restarts(&chain, &mut data, tip, &target, &q0, &q0, &settings);
    assert!(!configured.converged, "the configured restarts reach it: no test");
    let found = solve_pose_or_diagnose(&chain, &mut data, tip, &target, &q0, &q0, &settings).expect("the wider search");
    let reached = frame_placement(&chain, &mut data, &found.q, tip);
    assert!((reached.translation.vector - target.translation.vector).norm() < 1e-9);
    assert!((reached.rotation.inverse() * target.rotation).angle() < 1e-9);
    assert!(found.q.iter().all(|q| (-2.0..=2.0).contains(q)), "{:?}", found.q);
}

/// The IK's choice among converged seeds: the solution nearer the rest
/// posture; at the same distance (the two postures mirror images about it),
/// the one farther from a joint limit, each margin a fraction of the ±2 rad range.
#[test]
fn ik_ties_go_to_the_larger_joint_limit_margin() {
    use postgrasp::kinematics::ik::{limit_margin, prefer};
    let chain = three_link();
    let rest = [0.0, 0.0, 0.0];
    let (near_limit, mid) = ([1.9, 0.0, 0.0], [0.0, 1.9 * 0.6, 1.9 * 0.8]);
    // |near_limit - rest| = |mid - rest| = 1.9.
    assert!((limit_margin(&chain, &near_limit) - 0.1 / 4.0).abs() < 1e-12);
    assert!((limit_margin(&chain, &mid) - (2.0 - 1.52) / 4.0).abs() < 1e-12);
    assert!(prefer(&chain, &rest, &mid, &near_limit) && !prefer(&chain, &rest, &near_limit, &mid));
    // Not a tie: nearer wins whatever the margin.
    let nearer = [1.8, 0.0, 0.0];
    assert!(prefer(&chain, &rest, &nearer, &mid));
}
