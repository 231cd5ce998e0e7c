//! The paper pipeline (issue 3): IK convergence, path reproduction,
//! consistency of v and a, the object path, selection logic, failures as statuses.

mod common;

use common::{paper_setup, paper_tasks, repo};
use postgrasp::kinematics::frame_placement;
use postgrasp::metrics::objective::{select, Objective, Values};
use postgrasp::pipeline::{evaluate_run, trapezoid, RunStatus, Setup};
use postgrasp::planning::{GraspPath, Scene, Task, TimeLaw};
use postgrasp::Data;

/// All 30 runs converge (≤ 1e-6 m, 1e-6 rad at every waypoint, as the solver
/// reports) with every joint at least 0.05 rad inside its limits, and FK of every
/// waypoint's q reproduces the grasp path to 1e-9 (an independent recomputation).
#[test]
fn all_thirty_runs_converge_and_reproduce_the_path() {
    let setup = paper_setup(None);
    let mut d = Data::new(&setup.chain);
    let mut worst_margin = f64::INFINITY;
    for task in paper_tasks() {
        for g in &setup.scene.grasps {
            let r = evaluate_run(&setup, &task, g).unwrap();
            assert_eq!(r.status, RunStatus::Ok, "{} grasp {}: {}", task.name, g.number, r.status.describe());
            let m = r.metrics.as_ref().unwrap();
            worst_margin = worst_margin.min(m.min_limit_margin);
            let path = GraspPath::new(&task, &setup.scene.object, g.object_from_grasp);
            assert_eq!(r.waypoints.len(), path.intervals() + 1);
            for w in &r.waypoints {
                let x = frame_placement(&setup.chain, &mut d, &w.q, setup.frame);
                let want = path.at(w.t).base_from_grasp;
                let e = (x.to_homogeneous() - want.to_homogeneous()).amax();
                assert!(e <= 1e-9, "{} grasp {} t={}: FK differs from the path by {e:e}", task.name, g.number, w.t);
                for (i, b) in setup.chain.bodies.iter().enumerate() {
                    assert!(
                        w.q[i] >= b.limit.lower + 0.05 && w.q[i] <= b.limit.upper - 0.05,
                        "{} within 0.05 rad",
                        b.joint_name
                    );
                }
            }
        }
    }
    assert!(worst_margin >= 0.05, "worst margin {worst_margin}");
}

/// The grasp path composed with X_obj_grasp⁻¹ reproduces the task's object path,
/// which at the segment ends sits at the start pose plus the summed translations.
#[test]
fn grasp_path_inverts_to_the_object_path() {
    let setup = paper_setup(None);
    for task in paper_tasks() {
        for g in [&setup.scene.grasps[0], &setup.scene.grasps[9]] {
            let path = GraspPath::new(&task, &setup.scene.object, g.object_from_grasp);
            for w in path.waypoints() {
                let back = w.base_from_grasp * g.object_from_grasp.inverse();
                assert!((back.to_homogeneous() - w.base_from_object.to_homogeneous()).amax() <= 1e-12);
                // Orientation held.
                assert!(
                    (w.base_from_object.rotation.matrix() - setup.scene.object.base_from_object.rotation.matrix())
                        .amax()
                        <= 1e-15
                );
            }
            let mut t = 0.0;
            let mut p = setup.scene.object.base_from_object.translation.vector;
            for seg in &task.segments {
                t += seg.duration;
                p += seg.translation;
                let w = path.at(t - 1e-12);
                assert!(
                    (w.base_from_object.translation.vector - p).norm() <= 1e-9,
                    "{} end of {}",
                    task.name,
                    seg.name
                );
                assert!(w.twist.norm() <= 1e-6, "at rest at segment ends");
            }
        }
    }
}

/// v and a are the derivatives of q: at a high sample rate central differences
/// agree to O(dt²); and J v = ẋ, J a + J̇ v = ẍ hold at every waypoint.
#[test]
fn velocities_and_accelerations_match_finite_differences() {
    let setup = paper_setup(None);
    let text = std::fs::read_to_string(repo("tasks/task3.toml"))
        .unwrap()
        .replace("sample_rate = 50.0", "sample_rate = 1000.0");
    let task = Task::from_toml(&text, "task3_fine", "task3 at 1 kHz").unwrap();
    let g = &setup.scene.grasps[3];
    let r = evaluate_run(&setup, &task, g).unwrap();
    assert_eq!(r.status, RunStatus::Ok);
    let w = &r.waypoints;
    let dt = w[1].t - w[0].t;
    let (mut ev, mut ea, mut vmax, mut amax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 1..w.len() - 1 {
        // The jerk of a minimum-jerk segment jumps at its ends: a second difference
        // straddling a boundary is off by ~h·Δjerk/6, so those stencils are left out.
        let straddles = w[k - 1].phase != w[k + 1].phase;
        for i in 0..7 {
            if straddles {
                continue;
            }
            let fv = (w[k + 1].q[i] - w[k - 1].q[i]) / (2.0 * dt);
            let fa = (w[k + 1].q[i] - 2.0 * w[k].q[i] + w[k - 1].q[i]) / (dt * dt);
            ev = ev.max((fv - w[k].v[i]).abs());
            ea = ea.max((fa - w[k].a[i]).abs());
            vmax = vmax.max(w[k].v[i].abs());
            amax = amax.max(w[k].a[i].abs());
        }
    }
    assert!(ev <= 1e-5 * vmax, "v vs finite differences: {ev:e} (max |v| {vmax})");
    assert!(ea <= 1e-5 * amax, "a vs finite differences: {ea:e} (max |a| {amax})");

    // Task-space consistency, with J̇ from finite differences of J along v.
    let chain = &setup.chain;
    let mut d = Data::new(chain);
    let path = GraspPath::new(&task, &setup.scene.object, g.object_from_grasp);
    for wp in w.iter().step_by(97) {
        let lwa = postgrasp::kinematics::ReferenceFrame::LocalWorldAligned;
        let j = postgrasp::kinematics::frame_jacobian(chain, &mut d, &wp.q, setup.frame, lwa).clone();
        let v = nalgebra::DVector::from_column_slice(&wp.v);
        let a = nalgebra::DVector::from_column_slice(&wp.a);
        let target = path.at(wp.t);
        assert!((&j * &v - target.twist).amax() <= 1e-9, "J v = twist at t={}", wp.t);
        let h = 1e-6;
        let qp: Vec<f64> = wp.q.iter().zip(&wp.v).map(|(q, v)| q + h * v).collect();
        let qm: Vec<f64> = wp.q.iter().zip(&wp.v).map(|(q, v)| q - h * v).collect();
        let jp = postgrasp::kinematics::frame_jacobian(chain, &mut d, &qp, setup.frame, lwa).clone();
        let jm = postgrasp::kinematics::frame_jacobian(chain, &mut d, &qm, setup.frame, lwa).clone();
        let jdot = (jp - jm) / (2.0 * h);
        assert!((&j * &a + jdot * &v - target.accel).amax() <= 1e-6, "J a + J̇ v = accel at t={}", wp.t);
    }
}

/// The screening integrator (Taylor predictor + Newton) against the RK4 reference
/// on all 30 paper runs: the same postures to 1e-5 rad and metrics to 1e-5 relative.
#[test]
fn taylor_screening_agrees_with_rk4() {
    let rk4 = paper_setup(None);
    let mut taylor = rk4.clone();
    taylor.scene.ik.integrator = postgrasp::kinematics::ik::Integrator::Taylor;
    let (mut dq, mut dm) = (0.0f64, 0.0f64);
    for task in &paper_tasks() {
        for g in &rk4.scene.grasps {
            let a = evaluate_run(&rk4, task, g).unwrap();
            let b = evaluate_run(&taylor, task, g).unwrap();
            assert_eq!(a.status, b.status, "{} grasp {}", task.name, g.number);
            for (x, y) in a.waypoints.iter().zip(&b.waypoints) {
                dq = dq.max(x.q.iter().zip(&y.q).map(|(u, v)| (u - v).abs()).fold(0.0, f64::max));
            }
            let (ma, mb) = (a.metrics.unwrap(), b.metrics.unwrap());
            for (u, v) in [(ma.h_tov, mb.h_tov), (ma.h_tme, mb.h_tme), (ma.h_tem, mb.h_tem)] {
                dm = dm.max((u - v).abs() / u.abs());
            }
        }
    }
    eprintln!("Taylor vs RK4: max |Δq| {dq:.3e} rad, max relative metric difference {dm:.3e}");
    assert!(dq <= 1e-5, "postures differ by {dq:e} rad");
    assert!(dm <= 1e-5, "metrics differ by {dm:e} relative");
}

/// Minimum-jerk and cubic laws: endpoints, and derivatives against finite differences.
#[test]
fn time_laws() {
    for law in [TimeLaw::MinimumJerk, TimeLaw::Cubic] {
        let d = 2.5;
        assert_eq!(law.eval(0.0, d).0, 0.0);
        assert!((law.eval(d, d).0 - 1.0).abs() < 1e-15);
        assert!(law.eval(0.0, d).1.abs() < 1e-15 && law.eval(d, d).1.abs() < 1e-15);
        for k in 1..20 {
            let t = d * k as f64 / 20.0;
            let h = 1e-5;
            let (sp, sm, s0) = (law.eval(t + h, d), law.eval(t - h, d), law.eval(t, d));
            assert!(((sp.0 - sm.0) / (2.0 * h) - s0.1).abs() < 1e-8);
            assert!(((sp.1 - sm.1) / (2.0 * h) - s0.2).abs() < 1e-7);
        }
    }
    let (_, _, acc0) = TimeLaw::MinimumJerk.eval(0.0, 1.0);
    assert!(acc0.abs() < 1e-15, "minimum jerk starts at zero acceleration");
}

#[test]
fn trapezoid_rule() {
    let s: Vec<f64> = (0..=100).map(|k| k as f64 / 100.0).collect();
    let f: Vec<f64> = s.iter().map(|x| 3.0 * x + 1.0).collect();
    assert!((trapezoid(&s, &f) - 2.5).abs() < 1e-14, "exact for linear functions");
    let f: Vec<f64> = s.iter().map(|x| x * x).collect();
    assert!((trapezoid(&s, &f) - 1.0 / 3.0 - 1.0 / 60000.0).abs() < 1e-14, "h²/6 error for x²");
}

/// The paper's three values, the others absent.
fn v3(x: [f64; 3]) -> Values {
    Values::from_fn(|o| match o {
        Objective::Tov => x[0],
        Objective::Tme => x[1],
        Objective::Tem => x[2],
        _ => f64::NAN,
    })
}

/// The paper's three of some values.
fn paper3(v: Option<Values>) -> Option<[f64; 3]> {
    v.map(|v| Objective::PAPER.map(|o| v[o]))
}

/// Normalisation by the maximum, best per objective, conflicts, ties and failed runs.
#[test]
fn selection_on_hand_made_numbers() {
    // Grasp 1 best in everything: no conflict.
    let s = select(&[1, 2, 3], &[Some(v3([4.0, 1.0, 2.0])), Some(v3([2.0, 3.0, 4.0])), Some(v3([1.0, 2.0, 3.0]))]);
    assert_eq!((s.best_tov, s.best_tme, s.best_tem, s.conflict), (Some(1), Some(1), Some(1), false));
    assert_eq!(paper3(s.normalised[0]), Some([1.0, 1.0 / 3.0, 0.5]));
    assert_eq!(paper3(s.normalised[2]), Some([0.25, 2.0 / 3.0, 0.75]));
    assert!(s.verdict.contains("grasp 1 is best in all three"));
    // One feasible grasp is not "best in all three": nothing was compared.
    let s = select(&[1, 2, 3], &[None, Some(v3([2.0, 3.0, 4.0])), None]);
    assert_eq!(s.best_tov, Some(2));
    assert!(s.verdict.contains("only grasp") && !s.verdict.contains("best in all three"), "{}", s.verdict);
    // Paper task 2's pattern: effort and effective mass favour 1, TOV 6.
    let vals: Vec<_> = (1..=10).map(|g| Some(v3([if g == 6 { 9.0 } else { 1.0 }, g as f64, g as f64]))).collect();
    let s = select(&(1..=10).collect::<Vec<_>>(), &vals);
    assert_eq!((s.best_tov, s.best_tme, s.best_tem, s.conflict), (Some(6), Some(1), Some(1), true));
    assert!(s.verdict.contains("TOV favours grasp 6") && s.verdict.contains("effort grasp 1"));
    // Ties go to the lowest grasp number; failed runs take no part.
    let s = select(&[4, 2, 7], &[Some(v3([1.0, 1.0, 1.0])), Some(v3([1.0, 1.0, 1.0])), None]);
    assert_eq!((s.best_tov, s.best_tme, s.best_tem), (Some(2), Some(2), Some(2)));
    assert_eq!(paper3(s.normalised[2]), None);
    // A tie in every objective, the larger grasp number seen first: the smaller wins, maximised or minimised.
    let s = select(&[7, 3], &[Some(v3([1.0, 2.0, 3.0])), Some(v3([1.0, 2.0, 3.0]))]);
    assert_eq!((s.best_tov, s.best_tme, s.best_tem), (Some(3), Some(3), Some(3)));
    let s = select(&[3, 7], &[Some(v3([1.0, 2.0, 3.0])), Some(v3([1.0, 2.0, 3.0]))]);
    assert_eq!((s.best_tov, s.best_tme, s.best_tem), (Some(3), Some(3), Some(3)));
    // An objective that is 0 for every grasp (TOV at a singular pose) normalises to 0, not 0/0.
    let s = select(&[1, 2], &[Some(v3([0.0, 1.0, 2.0])), Some(v3([0.0, 2.0, 1.0]))]);
    assert_eq!((paper3(s.normalised[0]), paper3(s.normalised[1])), (Some([0.0, 0.5, 1.0]), Some([0.0, 1.0, 0.5])));
    let s = select(&[1], &[None]);
    assert_eq!(s.best_tov, None);
    assert!(s.verdict.contains("no grasp"));
}

/// A task that carries the object out of reach is a status with where and why, not a crash.
#[test]
fn unreachable_task_is_ik_failed() {
    let setup = paper_setup(None);
    let text = "description = 'too far'\nsample_rate = 50.0\n[[segments]]\nname = 'reach_out'\ntranslation = [1.5, 0.0, 0.0]\nduration = 2.0\n";
    let task = Task::from_toml(text, "far", "far.toml").unwrap();
    let r = evaluate_run(&setup, &task, &setup.scene.grasps[0]).unwrap();
    let f = match &r.status {
        RunStatus::IkFailed(f) => {
            assert_eq!(f.phase, "reach_out");
            assert!(f.waypoint > 0 && f.position_error > 1e-6);
            // Waypoint k of a 50 Hz task is at k / 50 s.
            assert!((f.time - f.waypoint as f64 / 50.0).abs() < 1e-12, "{f:?}");
            f.clone()
        }
        other => panic!("expected ik_failed, got {other:?}"),
    };
    assert!(r.status.describe().starts_with("ik_failed in reach_out at t = "), "{}", r.status.describe());
    assert!(r.metrics.is_none());
    // The simulation's references (1 kHz) fail in the same phase within one 50 Hz sample of it.
    let sim = postgrasp::sim::simulate_run(&setup, &task, &setup.scene.grasps[0], &Default::default()).unwrap();
    match &sim.summary.status {
        postgrasp::sim::SimStatus::IkFailed(g) => {
            assert_eq!(g.phase, f.phase);
            assert!(
                g.time <= f.time + 1e-9 && g.time > f.time - 1.0 / 50.0 - 1e-9,
                "{} s against {} s",
                g.time,
                f.time
            );
        }
        other => panic!("expected ik_failed, got {other:?}"),
    }
    assert!(!sim.summary.ran(), "a run whose references failed never ran");
}

/// Gravity off (as PyKDL ran) leaves kinematic metrics unchanged and lowers effort.
#[test]
fn gravity_off_changes_only_effort() {
    let (on, off) = (paper_setup(Some(true)), paper_setup(Some(false)));
    let task = &paper_tasks()[1];
    let g = &on.scene.grasps[5];
    let (a, b) =
        (evaluate_run(&on, task, g).unwrap().metrics.unwrap(), evaluate_run(&off, task, g).unwrap().metrics.unwrap());
    assert!((a.h_tov - b.h_tov).abs() <= 1e-12 * a.h_tov && (a.h_tem - b.h_tem).abs() <= 1e-12 * a.h_tem);
    assert!(b.h_tme < 0.01 * a.h_tme, "without gravity only inertial torques remain: {} vs {}", b.h_tme, a.h_tme);
}

fn scene_err(text: &str) -> String {
    Scene::from_toml(text, "bad_scene.toml", Some(repo("scenes"))).unwrap_err().to_string()
}

/// Scene and task files: syntax errors with line and column, unknown keys, bad values named.
#[test]
fn bad_scene_and_task_files() {
    let good = std::fs::read_to_string(repo("scenes/paper.toml")).unwrap();
    let e = scene_err(&good.replace("mass = 0.4", "mass = -0.4"));
    assert!(e.contains("bad_scene.toml") && e.contains("object.mass") && e.contains("-0.4"), "{e}");
    let e = scene_err(&good.replace("depth = 0.05", "depth = 0.05\ncolour = 'red'"));
    assert!(e.contains("unknown field") && e.contains("colour") && e.contains("line"), "{e}");
    let e = scene_err(&good.replace("y_last = 0.22", "y_last = 0.3"));
    assert!(e.contains("grasps.y_last") && e.contains("outside the object"), "{e}");
    let e = scene_err(&good.replace("position = [0.68, 0.46, -0.10]", "position = [0.68, 0.46, 0.10]"));
    assert!(e.contains("object.position") && e.contains("stand on the table"), "{e}");
    let e = scene_err(&good.replace("size = [0.15, 0.5, 0.2]", "size = [0.15, 0.5]"));
    assert!(e.contains("bad_scene.toml") && e.contains("line"), "{e}");
    let e = scene_err(&good.replace("kp = 400.0", "kp = nan"));
    assert!(e.contains("controller") && e.contains("NaN"), "{e}");
    let task = std::fs::read_to_string(repo("tasks/task1.toml")).unwrap();
    let terr = |t: &str| Task::from_toml(t, "t", "bad_task.toml").unwrap_err().to_string();
    let e = terr(&task.replace("duration = 3.0", "duration = 0.0"));
    assert!(e.contains("segments[1].duration") && e.contains("got 0"), "{e}");
    let e = terr(&task.replace("sample_rate = 50.0", "sample_rate = 0"));
    assert!(e.contains("sample_rate"), "{e}");
    let quintic = task.replacen("time_law = \"minimum_jerk\"", "time_law = \"quintic\"", 1);
    assert_ne!(quintic, task, "the replacement changed the task");
    let e = terr(&quintic);
    assert!(e.contains("quintic") && e.contains("line"), "{e}");
    let e = terr(&task.replace("duration = 1.5\n", "duration = \"long\"\n"));
    assert!(e.contains("bad_task.toml") && e.contains("line"), "{e}");
    // A start posture outside the limits is named with its joint.
    let bad = good.replace("left_e1 = 1.9400238130755056", "left_e1 = 3.0");
    let s = Scene::from_toml(&bad, "bad_scene.toml", Some(repo("scenes"))).unwrap();
    let e = Setup::new(s, None).unwrap_err().to_string();
    assert!(e.contains("robot.start.left_e1") && e.contains("outside"), "{e}");
}
