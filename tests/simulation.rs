//! The simulated pick and place (issue 4): tracking, torque agreement with the
//! analytic core, placement, no saturation, a negative control, determinism.

mod common;

use common::repo;
use postgrasp::pipeline::Setup;
use postgrasp::planning::Task;
use postgrasp::sim::{simulate_run, SimOptions, SimStatus};

fn setup() -> Setup {
    common::paper_setup(None)
}

fn task(i: usize) -> Task {
    Task::from_file(&repo(&format!("tasks/task{i}.toml"))).unwrap()
}

/// For each task, two grasps: tracking ≤ 1e-4 rad, per-joint relative RMS of
/// |τ_applied − τ_analytic| ≤ 1e-3, object placed within 1 mm, no saturation,
/// and the simulator's own states replayed through RNEA within 1e-3 N·m.
#[test]
fn simulated_runs_match_the_analytic_core() {
    check_runs(&setup(), [(1, [4, 7]), (2, [3, 8]), (3, [2, 6])]);
}

/// The same tolerances on the Panda and the UR5 (issue 13).
#[test]
fn panda_and_ur5_runs_match_the_analytic_core() {
    for scene in ["scenes/panda.toml", "scenes/ur5.toml"] {
        let s = Setup::new(postgrasp::planning::Scene::from_file(&repo(scene)).unwrap(), None).unwrap();
        check_runs(&s, [(1, [1, 10]), (2, [5, 6]), (3, [3, 9])]);
    }
}

fn check_runs(s: &Setup, runs: [(usize, [usize; 2]); 3]) {
    for (t, grasps) in runs {
        let task = task(t);
        for g in grasps {
            let r = simulate_run(s, &task, &s.scene.grasps[g - 1], &SimOptions::default()).unwrap().summary;
            let ctx = format!("{}: task{t} grasp {g}", s.scene.source);
            assert_eq!(r.status, SimStatus::Ok, "{ctx}");
            assert_eq!(r.saturation_steps, 0, "{ctx}");
            assert!(r.max_tracking_error <= 1e-4, "{ctx}: tracking {:e}", r.max_tracking_error);
            for (j, rel) in r.rel_rms_tau_diff.iter().enumerate() {
                assert!(*rel <= 1e-3, "{ctx}: joint {j} relative RMS torque difference {rel:e}");
            }
            assert!(r.final_object_error <= 1e-3, "{ctx}: placed {:e} m from target", r.final_object_error);
            assert!(r.max_object_error <= 1e-3, "{ctx}: object left its path by {:e} m", r.max_object_error);
            assert!(r.replay_max <= 1e-3, "{ctx}: replay residual {:e}", r.replay_max);
            // The object was grasped where the plan put the tool (to the contact solver's settling).
            let want = s.scene.grasps[g - 1].object_from_grasp.inverse().translation.vector;
            let got = nalgebra::Vector3::from(r.grasp_offset);
            assert!((got - want).norm() <= 5e-4, "{ctx}: grasp offset {got:?} vs {want:?}");
        }
    }
}

/// Negative control: a controller that ignores the object tracks clearly worse,
/// so the regression test above can see a model mismatch.
#[test]
fn ignoring_the_payload_is_visible() {
    let s = setup();
    let task = task(3);
    let g = &s.scene.grasps[3];
    let good = simulate_run(&s, &task, g, &SimOptions::default()).unwrap().summary;
    let bad =
        simulate_run(&s, &task, g, &SimOptions { ignore_payload: true, ..SimOptions::default() }).unwrap().summary;
    assert!(
        bad.max_tracking_error > 20.0 * good.max_tracking_error,
        "{:e} vs {:e}",
        bad.max_tracking_error,
        good.max_tracking_error
    );
    assert!(bad.max_tracking_error > 1e-3);
    let worst_rel = bad.rel_rms_tau_diff.iter().copied().fold(0.0, f64::max);
    assert!(worst_rel > 1e-2, "the torque comparison sees the missing payload: {worst_rel:e}");
}

/// Torque saturation and divergence are statuses, not crashes, and each status's
/// figures are the step log's: grasp 10 of task 2 asks more of the shoulder (s1) than
/// its 50 N·m URDF limit while lifting and diverges; grasp 9 of task 1 saturates and
/// still tracks. From the log: a step saturated is one with an applied torque at its
/// joint's effort limit (the controller clamps to it); the first saturated joint is
/// the first in chain order at the first such step; a diverged run stops at the
/// first step whose largest |q - q_ref| is beyond 0.2 rad, naming that joint.
#[test]
fn saturation_and_divergence_are_statuses() {
    let s = setup();
    let at_limit = |tau: &[f64]| tau.iter().zip(&s.chain.bodies).position(|(t, b)| t.abs() >= b.limit.effort);
    let worst = |l: &postgrasp::sim::StepLog| {
        l.q.iter().zip(&l.q_ref).map(|(a, b)| (a - b).abs()).enumerate().fold((0, 0.0), |m, (i, e)| {
            if e > m.1 {
                (i, e)
            } else {
                m
            }
        })
    };
    let r = simulate_run(&s, &task(2), &s.scene.grasps[9], &SimOptions::default()).unwrap();
    let last = r.log.last().unwrap();
    let (j, error) = worst(last);
    assert!(error > 0.2, "the last step is beyond the bound: {error}");
    assert!(r.log[..r.log.len() - 1].iter().all(|l| worst(l).1 <= 0.2), "and no step before it");
    let joint = s.chain.bodies[j].joint_name.clone();
    assert!(joint.starts_with("left_"), "{joint}");
    assert_eq!(r.summary.status, SimStatus::Diverged { time: last.t, joint, error });
    let saturated = r.log.iter().filter(|l| at_limit(&l.tau).is_some()).count();
    assert!(saturated > 0);
    assert_eq!(r.summary.saturation_steps, saturated);
    assert_eq!(r.summary.steps, r.log.len());
    assert!(r.log.len() < 12000, "the run stopped where it diverged");

    let r = simulate_run(&s, &task(1), &s.scene.grasps[8], &SimOptions::default()).unwrap();
    let (k, j) =
        r.log.iter().enumerate().find_map(|(k, l)| at_limit(&l.tau).map(|j| (k, j))).expect("a saturated step");
    let steps = r.log.iter().filter(|l| at_limit(&l.tau).is_some()).count();
    let joint = s.chain.bodies[j].joint_name.clone();
    eprintln!("task 1 grasp 9: {steps} saturated steps, the first at {} s on {joint}", r.log[k].t);
    assert_eq!(r.summary.status, SimStatus::Saturated { steps, first_time: r.log[k].t, joint });
    assert_eq!(r.summary.saturation_steps, steps);
}

/// Two runs give identical logs.
#[test]
fn simulation_is_deterministic() {
    let s = setup();
    let task = task(1);
    let g = &s.scene.grasps[4];
    let a = simulate_run(&s, &task, g, &SimOptions::default()).unwrap();
    let b = simulate_run(&s, &task, g, &SimOptions::default()).unwrap();
    assert_eq!(a.log.len(), b.log.len());
    for (x, y) in a.log.iter().zip(&b.log) {
        assert!(x.q == y.q && x.v == y.v && x.tau == y.tau && x.base_from_object == y.base_from_object, "t = {}", x.t);
    }
}

/// The analytic pipeline and the simulation reach the grasp by the same descent flow:
/// the simulation's reference at the start of the task is the analytic run's first waypoint
/// (sampled at 50 Hz there and 1 kHz here, so equal to integration accuracy), and the
/// analytic q at every task waypoint is the simulation's reference at that time.
#[test]
fn simulation_follows_the_analytic_trajectory() {
    let s = setup();
    let task = task(2);
    let g = &s.scene.grasps[5];
    let analytic = postgrasp::pipeline::evaluate_run(&s, &task, g).unwrap();
    let sim = simulate_run(&s, &task, g, &SimOptions::default()).unwrap();
    let t = &s.scene.timing;
    let t0 = t.approach + t.descend + t.hold;
    let mut worst = 0.0f64;
    for w in analytic.waypoints.iter().take(analytic.waypoints.len() - 1) {
        let k = ((t0 + w.t) / sim.summary.dt).round() as usize;
        let step = &sim.log[k];
        assert!((step.t - (t0 + w.t)).abs() < 1e-9);
        for i in 0..7 {
            worst = worst.max((step.q_ref[i] - w.q[i]).abs());
        }
    }
    assert!(worst <= 1e-6, "analytic and simulated references differ by {worst:e} rad");
}

/// The references of a whole pick and place (task 2, grasp 6), checked without
/// the code that made them: the control steps are contiguous in time (one per
/// `dt`, as many as the scene's phase durations add up to), each phase starts
/// where the scene says, the velocities and accelerations are the central
/// differences of the positions and velocities (so no phase boundary jumps),
/// the arm is at rest at the start, through both holds and at the end, and the
/// tool stands where the scene puts it: at the grasp when the hold starts, the
/// pre-grasp height above it along the approach axis when the descent starts,
/// moved by the task's net translation (−0.35 m in y, from tasks/task2.toml's
/// segments) at the release, and as high above that at the end of the retreat.
#[test]
fn references_are_smooth_and_reach_the_grasp_and_the_place() {
    use nalgebra::{Translation3, Vector3};
    use postgrasp::kinematics::frame_placement;
    use postgrasp::model::Data;
    let s = setup();
    let task = task(2);
    let g = &s.scene.grasps[5];
    let dt = SimOptions::default().world.dt;
    let r = postgrasp::sim::references::references(&s, &task, g, dt).unwrap();
    let t = &s.scene.timing;
    let n_of = |secs: f64| (secs / dt).round() as usize;
    let task_steps = n_of(task.duration());
    assert_eq!(r.descent_start, n_of(t.approach), "descent starts");
    assert_eq!(r.grasp_start, n_of(t.approach + t.descend), "grasp hold starts");
    assert_eq!(r.task_start, r.grasp_start + n_of(t.hold), "task starts");
    assert_eq!(r.release_start, r.task_start + task_steps, "release starts");
    assert_eq!(r.steps.len(), r.release_start + n_of(t.hold) + n_of(t.retreat) + 1, "retreat ends");
    let names: Vec<&str> = r.phases.iter().map(String::as_str).collect();
    assert_eq!(names, ["approach", "descend", "grasp", "lift", "move", "place", "release", "retreat"]);
    // Each phase starts where the scene's and the task's durations say.
    let starts = [
        0.0,
        t.approach,
        t.approach + t.descend,
        t.approach + t.descend + t.hold,
        t.approach + t.descend + t.hold + 1.5,
        t.approach + t.descend + t.hold + 4.5,
        t.approach + t.descend + t.hold + task.duration(),
        t.approach + t.descend + 2.0 * t.hold + task.duration(),
    ];
    for (p, &t0) in starts.iter().enumerate() {
        let k = n_of(t0);
        assert_eq!(r.steps[k].phase, p, "step {k} ({t0} s) is in phase {}", names[p]);
        assert!(k == 0 || r.steps[k - 1].phase == p - 1, "step {} is still in phase {}", k - 1, names[p - 1]);
    }
    // The task's steps (where the object's path and slip are measured) are those of
    // its phases, lift to place, and no others.
    let task_phases = 3..names.len() - 2;
    let in_task: Vec<usize> = (0..r.steps.len()).filter(|&k| r.in_task(k)).collect();
    let by_phase: Vec<usize> = (0..r.steps.len()).filter(|&k| task_phases.contains(&r.steps[k].phase)).collect();
    assert_eq!((in_task.len(), in_task.first(), in_task.last()), (task_steps, Some(&r.task_start), by_phase.last()));
    assert!(in_task == by_phase, "the task's steps are its phases' steps");
    // Derivatives against central differences, across every phase boundary.
    let (mut dv, mut da, mut vmax, mut amax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 1..r.steps.len() - 1 {
        let (a, b, c) = (&r.steps[k - 1], &r.steps[k], &r.steps[k + 1]);
        for j in 0..b.q.len() {
            dv = dv.max(((c.q[j] - a.q[j]) / (2.0 * dt) - b.v[j]).abs());
            da = da.max(((c.v[j] - a.v[j]) / (2.0 * dt) - b.a[j]).abs());
            vmax = vmax.max(b.v[j].abs());
            amax = amax.max(b.a[j].abs());
        }
    }
    eprintln!(
        "central differences: v off by {dv:e} rad/s (|v| <= {vmax:.3}), a off by {da:e} rad/s² (|a| <= {amax:.3})"
    );
    assert!(dv <= 1e-5 * vmax && da <= 1e-2 * amax, "v off by {dv:e}, a off by {da:e}");
    let at_rest = |k: usize| r.steps[k].v.iter().chain(&r.steps[k].a).all(|x| x.abs() <= 1e-9);
    for k in [0, r.grasp_start, r.task_start - 1, r.release_start, r.steps.len() - 1] {
        assert!(at_rest(k), "step {k} is not at rest: {:?}", r.steps[k]);
    }
    // Where the tool is.
    let mut data = Data::new(&s.chain);
    let mut tool = |k: usize| frame_placement(&s.chain, &mut data, &r.steps[k].q, s.frame);
    let grasp = s.scene.object.base_from_object * g.object_from_grasp;
    let up = Translation3::new(0.0, 0.0, -s.scene.pregrasp_height);
    let place = Translation3::from(Vector3::new(0.0, -0.35, 0.0)) * grasp;
    let close = |a: &postgrasp::spatial::Pose, b: &postgrasp::spatial::Pose| {
        (a.translation.vector - b.translation.vector).norm() + (a.rotation.inverse() * b.rotation).angle()
    };
    let wanted = [
        (n_of(t.approach), grasp * up, "descent's start"),
        (r.grasp_start, grasp, "grasp"),
        (r.release_start, place, "release"),
        (r.steps.len() - 1, place * up, "retreat's end"),
    ];
    for (k, want, what) in wanted {
        let got = tool(k);
        assert!(close(&got, &want) <= 1e-6, "{what} (step {k}): tool at {got:?}, wanted {want:?}");
    }
}

/// A run's summary is its step log reduced, recomputed here from the log and
/// closed forms, not the code that made it (task 2, grasp 6): the step count,
/// the largest |q − q_ref|, per joint the RMS and the largest |τ − τ_ff| and the
/// RMS relative to the applied torque's, the object's distance from its place
/// (where it started, moved −0.35 m in y), and its largest distance during the
/// task from the planned path, tasks/task2.toml's three minimum-jerk segments
/// evaluated here. A placement tolerance below the run's own error makes it
/// `misplaced` by that error.
#[test]
fn the_summary_is_the_step_log_reduced() {
    use nalgebra::Vector3;
    let s = setup();
    let task = task(2);
    let g = &s.scene.grasps[5];
    let run = simulate_run(&s, &task, g, &SimOptions::default()).unwrap();
    let (r, log) = (&run.summary, &run.log);
    assert_eq!(r.status, SimStatus::Ok);
    assert_eq!(r.steps, log.len());
    let close =
        |a: f64, b: f64, what: &str| assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-9), "{what}: {a:e} vs {b:e}");
    let tracking = log.iter().flat_map(|l| l.q.iter().zip(&l.q_ref).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
    close(r.max_tracking_error, tracking, "max tracking error");
    let n = log.len() as f64;
    assert_eq!(r.rms_tau_diff.len(), s.chain.nv());
    for j in 0..s.chain.nv() {
        let d: Vec<f64> = log.iter().map(|l| l.tau[j] - l.tau_ff[j]).collect();
        let rms = (d.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
        let applied = (log.iter().map(|l| l.tau[j] * l.tau[j]).sum::<f64>() / n).sqrt();
        close(r.rms_tau_diff[j], rms, &format!("joint {j} rms"));
        close(r.max_tau_diff[j], d.iter().fold(0.0, |m: f64, x| m.max(x.abs())), &format!("joint {j} max"));
        close(r.rel_rms_tau_diff[j], rms / applied, &format!("joint {j} relative rms"));
    }
    let start = s.scene.object.base_from_object.translation.vector;
    let place = start + Vector3::new(0.0, -0.35, 0.0);
    let last = log.last().unwrap().base_from_object.translation.vector;
    close(r.final_object_error, (last - place).norm(), "final object error");
    // The planned object: lift 0.10 m in 1.5 s, -0.35 m in y in 3 s, down 0.10 m in 1.5 s.
    let segments = [
        (Vector3::new(0.0, 0.0, 0.10), 1.5),
        (Vector3::new(0.0, -0.35, 0.0), 3.0),
        (Vector3::new(0.0, 0.0, -0.10), 1.5),
    ];
    let planned = |t: f64| {
        let (mut p, mut t0) = (start, 0.0);
        for (d, len) in segments {
            let x = ((t - t0) / len).clamp(0.0, 1.0);
            p += d * (x * x * x * (10.0 - 15.0 * x + 6.0 * x * x));
            t0 += len;
        }
        p
    };
    let t_task = {
        let t = &s.scene.timing;
        t.approach + t.descend + t.hold
    };
    let in_task = |l: &&postgrasp::sim::StepLog| (3..=5).contains(&l.phase);
    let off = |shift: f64| {
        log.iter()
            .filter(in_task)
            .map(|l| (l.base_from_object.translation.vector - planned(l.t + shift - t_task)).norm())
            .fold(0.0, f64::max)
    };
    eprintln!("object from its path: {:e} m at the step's start, {:e} m at its end", off(0.0), off(r.dt));
    close(r.max_object_error, off(r.dt), "max object error");
    // The replay: the plant's RNEA on the simulator's own q, v and finite-difference
    // accelerations (v of the next step), against the applied torque. The plant is the
    // arm, and from the grasp to the release the arm holding the object where it was
    // when the hand closed (its pose after the last free step, in the tool frame at the
    // grasp step's q); the grasp's and the release's steps, where the mass changes, are
    // left out; the last step's next velocity is the run's end state. Every other step is
    // in, so leaving in either of those two (one more of ~12000 steps) moves the RMS by
    // more than the 1e-9 allowed.
    let first = |phase: usize| log.iter().position(|l| l.phase == phase).unwrap();
    let (grasp_k, release_k) = (first(2), first(run.phases.len() - 2));
    let mut arm_data = postgrasp::Data::new(&s.chain);
    let tool = postgrasp::kinematics::frame_placement(&s.chain, &mut arm_data, &log[grasp_k].q, s.frame);
    let held = s.chain.with_payload(&s.payload(tool.inverse() * log[grasp_k - 1].base_from_object)).unwrap();
    let mut held_data = postgrasp::Data::new(&held);
    let end_v = &run.end.as_ref().expect("the state after the last step").1;
    let mut residual = |k: usize| {
        let (l, next) = (&log[k], log.get(k + 1).map_or(end_v, |n| &n.v));
        let a: Vec<f64> = next.iter().zip(&l.v).map(|(x, y)| (x - y) / r.dt).collect();
        let (plant, data) =
            if (grasp_k..release_k).contains(&k) { (&held, &mut held_data) } else { (&s.chain, &mut arm_data) };
        let tau = postgrasp::dynamics::rnea(plant, data, &l.q, &l.v, &a);
        tau.iter().zip(&l.tau).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
    };
    let all: Vec<f64> = (0..log.len()).map(&mut residual).collect();
    let rms = |x: &[f64]| (x.iter().map(|x| x * x).sum::<f64>() / x.len() as f64).sqrt();
    let residuals: Vec<f64> =
        all.iter().enumerate().filter(|&(k, _)| k != grasp_k && k != release_k).map(|(_, x)| *x).collect();
    let replay_max = residuals.iter().copied().fold(0.0, f64::max);
    let replay_rms = rms(&residuals);
    eprintln!("replay: max {:e} vs {replay_max:e}, rms {:e} vs {replay_rms:e} N·m", r.replay_max, r.replay_rms);
    for (what, extra) in [
        ("grasp step", vec![all[grasp_k]]),
        ("release step", vec![all[release_k]]),
        ("both", vec![all[grasp_k], all[release_k]]),
    ] {
        let moved = rms(&[&residuals[..], &extra[..]].concat()) / replay_rms - 1.0;
        eprintln!("the {what} left in ({extra:?} N·m): the RMS moves by {moved:e} of itself");
        assert!(moved.abs() > 1e-7, "the test would not see the {what} replayed");
    }
    assert!((r.replay_max - replay_max).abs() <= 1e-9 * replay_max, "replay max");
    assert!((r.replay_rms - replay_rms).abs() <= 1e-9 * replay_rms, "replay rms");
    let tight = SimOptions { placement_tolerance: 0.5 * r.final_object_error, ..SimOptions::default() };
    let misplaced = simulate_run(&s, &task, g, &tight).unwrap().summary;
    assert_eq!(misplaced.status, SimStatus::Misplaced { error: r.final_object_error });
}
