//! rapier's multibody against the analytic model: body poses equal FK, and the
//! simulator's own states replayed through RNEA give back the applied torques:
//! exactly at rest, and while moving up to rapier's semi-implicit Coriolis
//! term, which is O(dt) (halving dt halves the residual), not a model mismatch.

mod common;

use common::*;
use postgrasp::dynamics::{gravity_torques, rnea};
use postgrasp::engine::{SimWorld, WorldOptions};
use postgrasp::kinematics::forward_kinematics;
use postgrasp::Data;

const Q0: [f64; 7] = [-0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.5];

/// Drive the arm with gravity compensation plus a PD towards a slow sinusoid for `t_end` s;
/// return the largest |RNEA(q_k, v_k, (v_{k+1} − v_k)/dt) − τ_k| and the largest |τ|.
fn replay(dt: f64, t_end: f64) -> (f64, f64, f64) {
    let chain = arm_chain(&project_tree(), "left");
    let mut sim = SimWorld::new(&chain, None, &Q0, WorldOptions { dt, ..WorldOptions::default() });
    let mut d = Data::new(&chain);
    let (mut worst, mut scale, mut vmax) = (0.0f64, 0.0f64, 0.0f64);
    let steps = (t_end / dt).round() as usize;
    for k in 0..steps {
        let (q, v) = sim.state();
        let t = k as f64 * dt;
        let mut tau = gravity_torques(&chain, &mut d, &q).clone();
        for i in 0..7 {
            let q_ref = Q0[i] + 0.3 * (1.5 * t + i as f64).sin() - 0.3 * (i as f64).sin();
            let v_ref = 0.45 * (1.5 * t + i as f64).cos();
            tau[i] += 60.0 * (q_ref - q[i]) + 12.0 * (v_ref - v[i]);
        }
        sim.set_torques(tau.as_slice());
        sim.step();
        let (_, v1) = sim.state();
        let a: Vec<f64> = v1.iter().zip(&v).map(|(x, y)| (x - y) / dt).collect();
        let err = (rnea(&chain, &mut d, &q, &v, &a) - &tau).amax();
        if k == 0 {
            assert!(err <= 1e-12 * tau.amax(), "at rest the replay is exact: {err:e}");
        }
        worst = worst.max(err);
        scale = scale.max(tau.amax());
        vmax = vmax.max(v.iter().fold(0.0, |m: f64, x| m.max(x.abs())));
    }
    (worst, scale, vmax)
}

#[test]
fn rapier_matches_the_model() {
    let chain = arm_chain(&project_tree(), "left");
    let sim = SimWorld::new(&chain, None, &Q0, WorldOptions::default());
    let (q, v) = sim.state();
    assert!(rel_err(&q, &Q0) < 1e-14 && v.iter().all(|x| x.abs() < 1e-15));
    let poses = forward_kinematics(&chain, &mut Data::new(&chain), &Q0).to_vec();
    for (i, p) in poses.iter().enumerate() {
        let s = sim.body_pose(i).unwrap();
        assert!((s.to_homogeneous() - p.to_homogeneous()).amax() < 1e-12, "body {i} pose differs from FK");
    }
    let (e1, scale, vmax) = replay(1e-3, 2.0);
    let (e2, _, _) = replay(5e-4, 2.0);
    eprintln!("replay residual: {e1:.3e} N·m at dt = 1 ms, {e2:.3e} at 0.5 ms (max |τ| {scale:.1} N·m, max |v| {vmax:.2} rad/s)");
    assert!(e1 <= 1e-3 * scale, "residual {e1:e} N·m is more than 1e-3 of the torque");
    let ratio = e1 / e2;
    assert!((1.6..2.4).contains(&ratio), "the residual should halve with dt (first order), ratio {ratio}");
}

/// A chain with a prismatic joint in rapier (the Panda's arm and its left finger,
/// 7 revolute joints and a slide): poses equal FK, the replay through RNEA is
/// within 1e-4 of the torque scale at rest (4e-5 measured; revolute chains: exact)
/// and first order in dt while moving, as for revolute joints.
#[test]
fn prismatic_joint_in_rapier_matches_the_model() {
    let tree = postgrasp::model::RobotTree::from_file(repo("urdf/panda.urdf")).unwrap();
    let chain = postgrasp::model::Chain::new(&tree, "panda_link0", "panda_leftfinger", &Default::default()).unwrap();
    assert!(chain.bodies[7].is_prismatic());
    let q0 = [0.2, -0.5, 0.1, -2.0, 0.1, 1.6, 0.6, 0.02];
    let run = |dt: f64| -> f64 {
        let mut sim = SimWorld::new(&chain, None, &q0, WorldOptions { dt, ..WorldOptions::default() });
        let (q, _) = sim.state();
        assert!(rel_err(&q, &q0) < 1e-14, "{q:?}");
        let poses = forward_kinematics(&chain, &mut Data::new(&chain), &q0).to_vec();
        for (i, p) in poses.iter().enumerate() {
            let s = sim.body_pose(i).unwrap();
            assert!((s.to_homogeneous() - p.to_homogeneous()).amax() < 1e-12, "body {i} pose differs from FK");
        }
        let mut d = Data::new(&chain);
        let (mut worst, mut rest) = (0.0f64, 0.0f64);
        for k in 0..(1.0 / dt).round() as usize {
            let (q, v) = sim.state();
            let t = k as f64 * dt;
            let mut tau = gravity_torques(&chain, &mut d, &q).clone();
            for i in 0..8 {
                let amp = if i == 7 { 0.01 } else { 0.2 };
                let q_ref = q0[i] + amp * (2.0 * t + i as f64).sin() - amp * (i as f64).sin();
                tau[i] += 40.0 * (q_ref - q[i]) + 8.0 * (2.0 * amp * (2.0 * t + i as f64).cos() - v[i]);
            }
            sim.set_torques(tau.as_slice());
            sim.step();
            let (_, v1) = sim.state();
            let a: Vec<f64> = v1.iter().zip(&v).map(|(x, y)| (x - y) / dt).collect();
            let err = (rnea(&chain, &mut d, &q, &v, &a) - &tau).amax();
            if k == 0 {
                rest = err / tau.amax();
            }
            worst = worst.max(err);
        }
        eprintln!("dt {dt}: at rest {rest:e} of the largest torque");
        // Revolute chains replay exactly at rest (1e-14); with a prismatic link rapier's
        // accelerations differ by 4e-5 of the torque scale (measured; not located inside rapier).
        assert!(rest <= 1e-4, "at rest the replay is exact up to rapier's prismatic link: {rest:e}");
        worst
    };
    let (e1, e2) = (run(1e-3), run(5e-4));
    eprintln!("prismatic chain replay residual: {e1:.3e} at dt = 1 ms, {e2:.3e} at 0.5 ms");
    assert!(e1 < 1e-2, "{e1:e}");
    assert!((1.5..2.5).contains(&(e1 / e2)), "first order in dt: {e1:e} vs {e2:e}");
}

/// The held object is folded into the wrist body: before release the arm moves
/// as arm + payload (the analytic payload model replays its torques, the bare
/// arm does not); at release the object leaves from where the hand holds it with
/// the velocity our Jacobian gives that point, then flies ballistically; the arm
/// moves as the bare arm again.
#[test]
fn held_object_moves_with_the_hand_and_leaves_with_its_velocity() {
    use postgrasp::kinematics::{frame_jacobian, frame_placement, ReferenceFrame};
    use postgrasp::model::Payload;
    let s = paper_setup(None);
    let chain = &s.chain;
    let o = &s.scene.object;
    let mut d = Data::new(chain);
    let tool = frame_placement(chain, &mut d, &Q0, s.frame);
    // The box 0.05 m beyond the tool along its z, turned about it.
    let tool_from_object = postgrasp::spatial::Pose::from_parts(
        nalgebra::Translation3::new(0.0, 0.0, 0.05),
        nalgebra::Rotation3::from_euler_angles(0.0, 0.0, 0.4),
    );
    let mut props = postgrasp::sim::scene_props(&s, None);
    props.object.base_from_object = tool * tool_from_object;
    let dt = 1e-3;
    let mut sim = SimWorld::new(chain, Some(&props), &Q0, WorldOptions { dt, ..WorldOptions::default() });
    let wrist = chain.frames[s.frame].body.unwrap();
    let body_from_object = sim.attach_object(wrist).expect("attached");
    assert!(sim.attached());
    let body_from_frame = chain.frames[s.frame].body_from_frame;
    let loaded = chain
        .with_payload(&Payload {
            frame: s.scene.tool_frame.clone(),
            frame_from_com: body_from_frame.inverse() * body_from_object,
            mass: o.mass,
            inertia_com: o.inertia_com,
        })
        .unwrap();
    // Drive with `model`'s gravity compensation plus a PD towards a sinusoid; replay
    // the step through arm + payload and through the bare arm (residuals in that order).
    let drive = |sim: &mut SimWorld, k: usize, model: &postgrasp::model::Chain| {
        let (q, v) = sim.state();
        let t = k as f64 * dt;
        let mut tau = gravity_torques(model, &mut Data::new(model), &q).clone();
        for i in 0..7 {
            tau[i] += 60.0 * (Q0[i] + 0.3 * (1.5 * t + i as f64).sin() - 0.3 * (i as f64).sin() - q[i])
                + 12.0 * (0.45 * (1.5 * t + i as f64).cos() - v[i]);
        }
        sim.set_torques(tau.as_slice());
        sim.step();
        let (_, v1) = sim.state();
        let a: Vec<f64> = v1.iter().zip(&v).map(|(x, y)| (x - y) / dt).collect();
        let replay = |m: &postgrasp::model::Chain| (rnea(m, &mut Data::new(m), &q, &v, &a) - &tau).amax();
        (replay(&loaded), replay(chain))
    };
    let (mut held_loaded, mut held_bare) = (0.0f64, f64::INFINITY);
    for k in 0..400 {
        let (loaded_res, bare_res) = drive(&mut sim, k, &loaded);
        held_loaded = held_loaded.max(loaded_res);
        held_bare = held_bare.min(bare_res);
        // The object stays where the hand holds it.
        let (q, _) = sim.state();
        let expected = frame_placement(chain, &mut d, &q, s.frame) * tool_from_object;
        let got = sim.object_pose().unwrap();
        assert!((got.translation.vector - expected.translation.vector).norm() < 1e-12, "step {k}");
    }
    assert!(held_loaded < 0.02, "held: arm + payload replays to {held_loaded:e} N·m");
    assert!(held_bare > 0.3, "held: the bare arm does not replay (best {held_bare:e} N·m)");

    // The hand's velocity at the object's CoM, from the tool frame's Jacobian.
    let (q, v) = sim.state();
    let j = frame_jacobian(chain, &mut d, &q, s.frame, ReferenceFrame::LocalWorldAligned).clone();
    let twist = j * nalgebra::DVector::from_column_slice(&v);
    let (lin, ang) = (twist.fixed_rows::<3>(0).into_owned(), twist.fixed_rows::<3>(3).into_owned());
    let before = sim.object_pose().unwrap();
    let p_tool = frame_placement(chain, &mut d, &q, s.frame).translation.vector;
    let v_com = lin + ang.cross(&(before.translation.vector - p_tool));
    assert!(v_com.norm() > 0.05, "the hand moves at release: {:e} m/s", v_com.norm());
    sim.release_object();
    assert!(!sim.attached());
    let (v_obj, w_obj) = sim.object_velocity().unwrap();
    assert!((v_obj - v_com).norm() < 1e-9 * v_com.norm(), "{v_obj} against {v_com}");
    assert!((w_obj - ang).norm() < 1e-9 * ang.norm(), "{w_obj} against {ang}");
    assert!((sim.object_pose().unwrap().translation.vector - before.translation.vector).norm() < 1e-12);

    // Free flight for one step (semi-implicit Euler: x₁ = x₀ + (v₀ + g dt) dt), far from the table.
    let (free_res_loaded, free_res_bare) = drive(&mut sim, 400, chain);
    let after = sim.object_pose().unwrap().translation.vector;
    let predicted = before.translation.vector + (v_com + chain.gravity * dt) * dt;
    assert!((after - predicted).norm() < 1e-9, "ballistic: {after} against {predicted}");
    assert!(free_res_bare < 0.02, "released: the bare arm replays to {free_res_bare:e} N·m");
    assert!(free_res_loaded > 0.3, "released: arm + payload does not replay ({free_res_loaded:e} N·m)");
}
