//! The friction grasp (issue 14): the simulated hold/slip threshold against
//! closed forms and the analytic grip model, the pad forces against the object's
//! momentum balance, the analytic prediction against the simulated status on the
//! paper's 30 runs, the arm's torques against inverse dynamics while the object
//! is held, the recorded slip and the slip status against the pose in the hand
//! recomputed from the logs, and determinism.

mod common;

use common::repo;
use postgrasp::pipeline::{evaluate_run, Setup};
use postgrasp::planning::{Scene, Task};
use postgrasp::sim::{simulate_run, GripAgreement, SimOptions, SimStatus};
use rayon::prelude::*;

/// `scenes/paper_friction.toml` with one grasp `y` from the CoM along the top
/// edge, squeeze `force` and pad friction `mu`.
fn scene_with(y: f64, force: f64, mu: f64) -> Setup {
    tilted(y, force, mu, 0.0)
}

/// [`scene_with`], the grasp tilted by `tilt` (rad) about its closing axis
/// (the pads stay flat on the box's faces; the approach leans towards −y).
fn tilted(y: f64, force: f64, mu: f64, tilt: f64) -> Setup {
    shallow(y, force, mu, tilt, None)
}

/// [`tilted`], the tool frame `depth` (m) below the top face if given (0.05 in the scene).
fn shallow(y: f64, force: f64, mu: f64, tilt: f64, depth: Option<f64>) -> Setup {
    let text = std::fs::read_to_string(repo("scenes/paper_friction.toml")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        let line = match key {
            "count" => "count = 1".to_string(),
            "y_first" | "y_last" => format!("{key} = {y}"),
            "force" => format!("force = {force}"),
            "friction" => format!("friction = {mu}"),
            "depth" if depth.is_some() => format!("depth = {}", depth.unwrap_or_default()),
            // Rz(π/2)·Rx(π)·Ry(tilt) = Rz(π/2)·Ry(−tilt)·Rx(π).
            "rpy" if tilt != 0.0 && line.contains("3.141592653589793") => {
                format!("rpy = [3.141592653589793, {}, 1.5707963267948966]", -tilt)
            }
            _ => line.to_string(),
        };
        out.push_str(&line);
        out.push('\n');
    }
    let scene = Scene::from_toml(&out, "friction test scene", Some(repo("scenes"))).unwrap();
    Setup::new(scene, None).unwrap()
}

/// A slow lift: 0.05 m in 3 s by minimum jerk, peak acceleration 0.032 m/s² (0.33 % of g).
fn slow_lift() -> Task {
    let text = "description = \"slow lift\"\nsample_rate = 50.0\n[[segments]]\nname = \"lift\"\ntranslation = [0.0, 0.0, 0.05]\nduration = 3.0\ntime_law = \"minimum_jerk\"\n";
    Task::from_toml(text, "slow_lift", "slow lift").unwrap()
}

fn holds(setup: &Setup, task: &Task) -> bool {
    let r = simulate_run(setup, task, &setup.scene.grasps[0], &SimOptions::default()).unwrap();
    match r.summary.status {
        SimStatus::Ok | SimStatus::Misplaced { .. } => true,
        SimStatus::Slipped { .. } | SimStatus::Dropped { .. } => false,
        s => panic!("neither held nor slipped: {s:?}"),
    }
}

/// The simulated threshold squeeze force between slipping and holding, by
/// bisection on [lo, hi] (lo must slip, hi hold) to 1/64 of the bracket's width.
fn threshold(y: f64, mu: f64, lo: f64, hi: f64) -> f64 {
    let task = slow_lift();
    assert!(!holds(&scene_with(y, lo, mu), &task), "{lo} N at y = {y} should slip");
    assert!(holds(&scene_with(y, hi, mu), &task), "{hi} N at y = {y} should hold");
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..6 {
        let mid = 0.5 * (lo + hi);
        if holds(&scene_with(y, mid, mu), &task) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The analytic model's required squeeze force along the slow lift at grasp `y`.
fn analytic(y: f64, mu: f64) -> f64 {
    let s = scene_with(y, 1.0, mu);
    let r = evaluate_run(&s, &slow_lift(), &s.scene.grasps[0]).unwrap();
    r.metrics.unwrap().grip_force_max.unwrap()
}

/// At the CoM, gravity only: the simulated threshold is m·g/(2μ) within 10 %
/// (the slow lift adds 0.33 %; measured +0.6 %). Off the CoM (0.12 m,
/// torsion-dominated: the torsion term is 3.5 times the shear term), the
/// simulated threshold against the analytic model's ellipsoidal limit surface
/// with the corner radius within 5 %: the bisection resolves 1.25 %, and
/// rapier's four corner points with Coulomb cones have a limit surface that
/// meets the ellipse at pure shear and pure torsion and may bulge outside it
/// between (a prototype measured 3.8 %; here +0.6 %).
#[test]
fn hold_slip_thresholds_match_the_closed_form_and_the_grip_model() {
    let mu = 0.5;
    let (m, g) = (0.4, 9.80665);
    let closed = m * g / (2.0 * mu);
    let off = 0.12;
    let a_off = analytic(off, mu);
    let cases = [(0.0, 0.6 * closed, 1.4 * closed), (off, 0.6 * a_off, 1.4 * a_off)];
    let found: Vec<f64> = cases.par_iter().map(|&(y, lo, hi)| threshold(y, mu, lo, hi)).collect();
    let a_centre = analytic(0.0, mu);
    assert!((a_centre / closed - 1.0).abs() < 0.005, "analytic at the CoM {a_centre} vs m g/(2 mu) {closed}");
    let rel = |x: f64, y: f64| (x / y - 1.0).abs();
    assert!(rel(found[0], closed) <= 0.10, "CoM: simulated {} N vs m g/(2 mu) = {closed} N", found[0]);
    assert!(rel(found[1], a_off) <= 0.05, "off-centre: simulated {} N vs analytic {a_off} N", found[1]);
    eprintln!(
        "thresholds: CoM simulated {:.4} N, closed form {closed:.4} N; {off} m off: simulated {:.4} N, analytic {a_off:.4} N",
        found[0], found[1]
    );
}

/// While the object is in the air, the pads' forces on it and gravity add up
/// to its mass times its acceleration (from its own simulated velocities): the
/// contact forces read from rapier's impulses are the ones it applied.
#[test]
fn pad_forces_balance_the_objects_momentum() {
    let s = scene_with(0.05, 20.0, 0.4);
    let task = Task::from_file(&repo("tasks/task1.toml")).unwrap();
    let r = simulate_run(&s, &task, &s.scene.grasps[0], &SimOptions::default()).unwrap();
    assert_eq!(r.summary.status, SimStatus::Ok, "{:?}", r.summary.status);
    let move_phase = r.phases.iter().position(|p| p == "move").unwrap();
    let dt = r.summary.dt;
    let m = s.scene.object.mass;
    let mut worst = 0.0f64;
    let steps: Vec<_> = r.log.iter().filter(|x| x.phase == move_phase).collect();
    let patch = s.pad_patch(&s.scene.grasps[0]).expect("the pads touch the box");
    let grasp_from_object = s.scene.grasps[0].object_from_grasp.inverse();
    assert!(steps.len() > 1000);
    for w in steps.windows(3) {
        // Central difference of the object's position: its acceleration at the middle step.
        let p = |k: usize| w[k].base_from_object.translation.vector;
        let a = (p(2) - 2.0 * p(1) + p(0)) / (dt * dt);
        let grip = w[2].grip.as_ref().unwrap();
        let f: nalgebra::Vector3<f64> = grip.pads.iter().map(|p| p.force()).sum();
        let residual = (f + s.chain.gravity * m - a * m).norm();
        worst = worst.max(residual);
        // The grasp's closing axis (tool y) in the base frame: finger +y (pad 0) pushes
        // the object along −y, finger −y along +y, each with the commanded squeeze.
        let closing =
            w[2].base_from_object.rotation * s.scene.grasps[0].object_from_grasp.rotation * nalgebra::Vector3::y();
        for (p, sign) in grip.pads.iter().zip([-1.0, 1.0]) {
            assert_eq!(p.points, 4, "a box pad on a box face touches at its four corners");
            assert!((p.normal - 20.0).abs() < 0.2, "squeeze {} N", p.normal);
            let along = sign * p.force().dot(&closing);
            assert!((along - 20.0).abs() < 0.3, "pad force along the closing axis {along} N");
            // Its centre of pressure, in the grasp's tool frame, lies on the box face the
            // pad presses (y = ±width/2) inside the contact rectangle of the pad patch
            // (2 mm: the slip in the hand and the contacts' penetration).
            let c = grasp_from_object * (w[2].base_from_object.inverse() * nalgebra::Point3::from(p.point));
            let off = c.coords - patch.centre;
            assert!(
                (off.y + sign * patch.width / 2.0).abs() < 2e-3
                    && off.x.abs() <= patch.side_x / 2.0 + 2e-3
                    && off.z.abs() <= patch.side_z / 2.0 + 2e-3,
                "pad's centre of pressure at {off:?} from the patch centre (patch {patch:?})"
            );
        }
    }
    // 2 % of the object's weight: the friction solver's convergence at 4 iterations.
    assert!(worst <= 0.02 * m * 9.81, "momentum residual {worst} N");
    // A pad's contact points are the ones that push: over the whole run, the closing
    // and the opening too, where a pad is near the object without pressing on it, a pad
    // counts points exactly when its force on the object is not zero.
    let (mut touching, mut near) = (0, 0);
    for x in &r.log {
        for p in x.grip.iter().flat_map(|g| &g.pads) {
            let pushes = p.force().norm() > 0.0;
            assert_eq!(p.points > 0, pushes, "t = {} s: {} points, force {:?} N", x.t, p.points, p.force());
            if pushes {
                touching += 1;
            } else {
                near += 1;
            }
        }
    }
    assert!(touching > 1000 && near > 0, "{touching} pad-steps touching, {near} not");
}

/// `scenes/paper_friction.toml`: the analytic prediction (grip margin ≥ 1
/// holds) against the simulated status on every run that neither saturates nor
/// diverges: at least 90 % agree, at least three hold and three slip; while
/// held, the arm's torques match the inverse dynamics of arm + fingers + object.
#[test]
fn the_grip_margin_predicts_the_simulated_grasps() {
    let s = Setup::new(Scene::from_file(&repo("scenes/paper_friction.toml")).unwrap(), None).unwrap();
    let tasks = common::paper_tasks();
    let pairs: Vec<(usize, usize)> = (0..3).flat_map(|t| (0..10).map(move |g| (t, g))).collect();
    let runs: Vec<_> = pairs
        .par_iter()
        .map(|&(t, g)| {
            let grasp = &s.scene.grasps[g];
            let margin = evaluate_run(&s, &tasks[t], grasp).unwrap().metrics.unwrap().grip_margin.unwrap();
            (t, g + 1, margin, simulate_run(&s, &tasks[t], grasp, &SimOptions::default()).unwrap().summary)
        })
        .collect();
    let (mut agree, mut eligible, mut held, mut slipped) = (0, 0, 0, 0);
    let mut disagreements = Vec::new();
    for (t, g, margin, r) in &runs {
        let kept = match r.status {
            SimStatus::Ok | SimStatus::Misplaced { .. } => Some(true),
            SimStatus::Slipped { .. } | SimStatus::Dropped { .. } => Some(false),
            _ => None,
        };
        // The reports' verdict: none for a run that saturated or diverged, or a
        // margin in 0.8..1.2; otherwise whether `margin >= 1.2` predicted the hold.
        let predicts = (!(0.8..1.2).contains(margin)).then_some(*margin >= 1.2);
        let expected = match (kept, predicts) {
            (Some(h), Some(p)) if r.saturation_steps == 0 => Some(h == p),
            _ => None,
        };
        assert_eq!(GripAgreement::verdict(*margin, r), expected, "task {} grasp {g}: margin {margin}, {r:?}", t + 1);
        // Had it saturated on the way and still held or slipped, it would not be compared
        // (the runs that saturate here end `saturated` or `diverged`, so one is made).
        let saturated = postgrasp::sim::SimSummary { saturation_steps: 1, ..r.clone() };
        assert_eq!(GripAgreement::verdict(*margin, &saturated), None, "task {} grasp {g}, saturated", t + 1);
        // The ends of the band, as documented: 0.8 itself predicts nothing, 1.2 a hold,
        // anything below 0.8 a slip.
        if let Some(h) = kept.filter(|_| r.saturation_steps == 0) {
            let at = |m: f64| GripAgreement::verdict(m, r);
            assert_eq!((at(0.8), at(1.2), at(0.8 - 1e-9)), (None, Some(h), Some(!h)), "task {} grasp {g}", t + 1);
        }
        let sim_holds = match r.status {
            SimStatus::Diverged { .. } => continue,
            _ if r.saturation_steps > 0 => continue,
            SimStatus::Ok | SimStatus::Misplaced { .. } => true,
            SimStatus::Slipped { .. } | SimStatus::Dropped { .. } => false,
            ref s => panic!("task {} grasp {g}: {s:?}", t + 1),
        };
        eligible += 1;
        if sim_holds {
            held += 1;
            for (j, (rms, rel)) in r.rms_tau_diff.iter().zip(&r.rel_rms_tau_diff).enumerate() {
                assert!(*rms <= 0.03, "task {} grasp {g} joint {j}: RMS torque difference {rms} N·m", t + 1);
                // Joints that carry load (RMS torque above 1 N·m) also relative to it.
                if rms / rel > 1.0 {
                    assert!(*rel <= 2e-3, "task {} grasp {g} joint {j}: relative RMS {rel}", t + 1);
                }
            }
            assert!(r.max_tracking_error <= 1e-3, "task {} grasp {g}: tracking {}", t + 1, r.max_tracking_error);
        } else {
            slipped += 1;
        }
        if sim_holds == (*margin >= 1.0) {
            agree += 1;
        } else {
            disagreements.push(format!("task {} grasp {g}: margin {margin:.3}, simulated {}", t + 1, r.status.label()));
        }
    }
    assert!(held >= 3 && slipped >= 3, "{held} held, {slipped} slipped");
    assert!(agree * 10 >= eligible * 9, "{agree} of {eligible} agree; {disagreements:?}");
    eprintln!("{agree} of {eligible} agree ({held} held, {slipped} slipped); disagreements: {disagreements:?}");
}

/// The object's slip in the hand at every task step `k` of a friction run,
/// measured without the run's own slip code: its pose in the hand recomputed
/// from the logged object pose and the tool pose by the analytic forward
/// kinematics of the logged joint positions, against the pose at the task's
/// start: `(k, mm, deg)`, the displacement of the object's point that was at the
/// pads' contact centre and the rotation angle.
fn slip_from_poses(s: &Setup, task: &Task, r: &postgrasp::sim::SimResult) -> Vec<(usize, f64, f64)> {
    use postgrasp::kinematics::frame_placement;
    use postgrasp::model::Data;
    let names: Vec<&str> = task.segments.iter().map(|g| g.name.as_str()).collect();
    let in_task: Vec<usize> =
        (0..r.log.len()).filter(|&k| names.contains(&r.phases[r.log[k].phase].as_str())).collect();
    let (first, last) = (in_task[0], *in_task.last().unwrap());
    assert_eq!(in_task.len(), last - first + 1, "the task's steps are contiguous");
    let patch = s.scene.gripper.patch(&s.scene.grasps[0], &s.scene.object.size).unwrap();
    let point = nalgebra::Point3::from(patch.centre);
    let mut data = Data::new(&s.chain);
    // State k of the log is before step k; its object pose is after it. The
    // pose in the hand after step k: tool from q of step k + 1, object of step k.
    let mut in_hand =
        |k: usize| frame_placement(&s.chain, &mut data, &r.log[k + 1].q, s.frame).inverse() * r.log[k].base_from_object;
    let x0 = in_hand(first - 1);
    (first..=last.min(r.log.len() - 2))
        .map(|k| {
            let x = in_hand(k);
            let mm = ((x * (x0.inverse() * point)) - point).norm() * 1e3;
            (k, mm, (x0.inverse() * x).rotation.angle().to_degrees())
        })
        .collect()
}

/// The slip the run records (per step and its maximum) equals the one
/// [`slip_from_poses`] measures. The grasp at the CoM with 0.8 of the squeeze
/// it needs slides by centimetres on the slow lift (50 mm measured; the two
/// measures agree to 1e-12 mm), so a measure off by any factor fails.
#[test]
fn the_recorded_slip_equals_the_pose_in_the_hand_from_the_logs() {
    let mu = 0.5;
    let need = analytic(0.0, mu);
    let s = scene_with(0.0, 0.8 * need, mu);
    let task = slow_lift();
    let r = simulate_run(&s, &task, &s.scene.grasps[0], &SimOptions::default()).unwrap();
    let (mut worst, mut max_slip) = (0.0f64, 0.0f64);
    for (k, mm, _) in slip_from_poses(&s, &task, &r) {
        let logged = r.log[k].grip.as_ref().unwrap().slip_mm;
        worst = worst.max((mm - logged).abs());
        max_slip = max_slip.max(mm);
    }
    eprintln!("slip from the poses: max {max_slip} mm, worst difference to the log {worst} mm");
    assert!(max_slip > 10.0, "the run should slip by centimetres: {max_slip} mm");
    assert!(worst < 1e-6 * max_slip.max(1.0), "recorded slip off the pose-based measure by {worst} mm");
    let summary = r.summary.max_slip_mm.unwrap();
    assert!((summary - max_slip).abs() <= 1e-6 * max_slip, "max_slip_mm {summary} vs {max_slip} from the poses");
}

/// A run's slip status is when the slip measured from the poses
/// ([`slip_from_poses`]) first went beyond 2 mm or 3° (the default thresholds),
/// whichever came first, with that measure's maxima, and the rotation it
/// records at every step is that measure's. The runs lose their grip in
/// different ways: at the CoM on a quick lift (0.05 m in 0.6 s, 0.97 of the
/// squeeze it needs) the box slides 6.4 mm down the pads and stops (only the
/// translation crosses); 0.12 m off the CoM on the slow lift the box turns
/// between the pads (the rotation crosses first). A top-down grasp's rotation
/// in the hand is a half-turn, for which a rotation measured the wrong way round
/// (x₀⁻¹·x⁻¹ for x₀⁻¹·x) has the same angle; two grasps tilted 0.3 rad about
/// the closing axis are not, one held (no crossing) and one turning. With half
/// the squeeze the box stays on the table and the hand rises past it: `dropped`
/// when it is 50 mm in the hand, or, grasped 0.02 m below its top face (the pads
/// leave it after 25 mm), at the 20th step in a row in which a pad touches nothing.
#[test]
fn the_slip_status_is_the_first_crossing_of_either_threshold() {
    let mu = 0.5;
    let quick = "description = \"quick lift\"\nsample_rate = 50.0\n[[segments]]\nname = \"lift\"\ntranslation = [0.0, 0.0, 0.05]\nduration = 0.6\ntime_law = \"minimum_jerk\"\n";
    let quick = Task::from_toml(quick, "quick_lift", "quick lift").unwrap();
    // (task, grasp y, share of the squeeze needed, tilt, depth, which crosses first: "mm", "deg" or "")
    let cases = [
        (&quick, 0.0, 0.97, 0.0, None, "mm"),
        (&slow_lift(), 0.12, 0.8, 0.0, None, "deg"),
        (&slow_lift(), 0.0, 1.5, 0.3, None, ""),
        (&slow_lift(), 0.12, 0.8, 0.3, None, "deg"),
        (&slow_lift(), 0.0, 0.5, 0.0, None, "mm"),
        (&slow_lift(), 0.0, 0.5, 0.0, Some(0.02), "mm"),
    ];
    for (task, y, share, tilt, depth, first) in cases {
        let ctx = format!(
            "grasp {y} m off the CoM, {} m deep, tilted {tilt} rad, {share} of the squeeze needed on the {}",
            depth.unwrap_or(0.05),
            task.description
        );
        let s = shallow(y, 1.0, mu, tilt, depth);
        let need = evaluate_run(&s, task, &s.scene.grasps[0]).unwrap().metrics.unwrap().grip_force_max.unwrap();
        let s = shallow(y, share * need, mu, tilt, depth);
        let r = simulate_run(&s, task, &s.scene.grasps[0], &SimOptions::default()).unwrap();
        let slip = slip_from_poses(&s, task, &r);
        for &(k, _, deg) in &slip {
            let logged = r.log[k].grip.as_ref().unwrap().slip_deg;
            assert!((deg - logged).abs() <= 1e-5, "{ctx}: step {k} recorded {logged}° in the hand, the poses {deg}°");
        }
        let crossing = |f: &dyn Fn(f64, f64) -> bool| slip.iter().find(|&&(_, mm, deg)| f(mm, deg)).map(|&(k, ..)| k);
        let (by_mm, by_deg) = (crossing(&|mm, _| mm > 2.0), crossing(&|_, deg| deg > 3.0));
        let crossed = match (by_mm, by_deg) {
            (Some(a), Some(b)) if a < b => "mm",
            (Some(_), None) => "mm",
            (_, Some(_)) => "deg",
            (None, None) => "",
        };
        assert_eq!(crossed, first, "{ctx}: crosses 2 mm at step {by_mm:?}, 3° at {by_deg:?}");
        // Dropped: 50 mm in the hand, or a pad touching nothing for 20 steps in a row.
        let mut streak = 0;
        let lost = slip.iter().find(|&&(k, ..)| {
            let pads = &r.log[k].grip.as_ref().unwrap().pads;
            streak = if pads.iter().any(|p| p.points == 0) { streak + 1 } else { 0 };
            streak >= 20
        });
        let drop = crossing(&|mm, _| mm > 50.0).into_iter().chain(lost.map(|&(k, ..)| k)).min();
        let (max_mm, max_deg) = slip.iter().fold((0.0f64, 0.0f64), |m, &(_, mm, deg)| (m.0.max(mm), m.1.max(deg)));
        match (by_mm.into_iter().chain(by_deg).min(), &r.summary.status) {
            _ if drop.is_some() => match r.summary.status {
                SimStatus::Dropped { time } => {
                    let k = drop.unwrap_or_default();
                    assert!((time - (r.log[k].t + r.summary.dt)).abs() < 1e-9, "{ctx}: dropped at {time} s, step {k}");
                }
                ref status => panic!("{ctx}: dropped at step {drop:?}, status {status:?}"),
            },
            (None, SimStatus::Ok | SimStatus::Misplaced { .. }) => {}
            (Some(k), SimStatus::Slipped { time, max_mm: mm, max_deg: deg }) => {
                // Step k's slip is tracked at the end of the step, t_k + dt.
                assert!((time - (r.log[k].t + r.summary.dt)).abs() < 1e-9, "{ctx}: slipped at {time} s, step {k}");
                assert!((mm - max_mm).abs() <= 1e-6 * max_mm && (deg - max_deg).abs() <= 1e-5, "{ctx}: {mm} mm {deg}°");
            }
            (k, status) => panic!("{ctx}: first crossing at step {k:?}, status {status:?}"),
        }
    }
}

/// Two friction runs give identical logs, pad forces and slip included.
#[test]
fn friction_runs_are_deterministic() {
    let s = scene_with(-0.17, 20.0, 0.4);
    let task = slow_lift();
    let a = simulate_run(&s, &task, &s.scene.grasps[0], &SimOptions::default()).unwrap();
    let b = simulate_run(&s, &task, &s.scene.grasps[0], &SimOptions::default()).unwrap();
    assert_eq!(a.log.len(), b.log.len());
    for (x, y) in a.log.iter().zip(&b.log) {
        assert!(x.q == y.q && x.tau == y.tau && x.base_from_object == y.base_from_object && x.grip == y.grip);
    }
}

/// The friction model needs its force and friction; the fixed model neither.
#[test]
fn the_friction_model_names_a_missing_key() {
    let text = std::fs::read_to_string(repo("scenes/paper_friction.toml")).unwrap();
    for (key, field) in [("force = 20.0", "gripper.force"), ("friction = 0.4", "gripper.friction")] {
        let bad = text.replace(key, "");
        let err = Scene::from_toml(&bad, "no_key.toml", Some(repo("scenes"))).unwrap_err().to_string();
        assert!(err.contains("no_key.toml") && err.contains(field) && err.contains("missing"), "{err}");
    }
    let fixed = text.replace("model = \"friction\"", "model = \"fixed\"").replace("force = 20.0", "");
    assert!(Scene::from_toml(&fixed, "fixed.toml", Some(repo("scenes"))).is_ok());
}

/// `--grasp-model friction` on a scene without force and friction exits 2 naming
/// the scene and the missing key, and writes nothing; a bad model name exits 2.
#[test]
fn the_grasp_model_flag_checks_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let o = common::bin()
        .args(["simulate", "--task", "tasks/task1.toml", "--grasp", "5", "--scene", "scenes/paper.toml"])
        .args(["--grasp-model", "friction", "--out"])
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--grasp-model friction") && err.contains("paper.toml") && err.contains("gripper.force"),
        "{err}"
    );
    assert!(!dir.path().join("out").exists());
    let o =
        common::bin().args(["sweep", "--grasp-model", "welded", "--out"]).arg(dir.path().join("out")).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("'welded' is not a grasp model: fixed or friction"), "{err}");
}

/// The pads touch the object from the descent on, not during the approach, a
/// joint-space move whose sweep may pass the open hand through the object:
/// started with the open hand across the box (grasp 5 turned a quarter about the
/// tool axis, the pads, at most 0.16 m apart, inside the box's 0.5 m length), the
/// approach leaves the box where it settles on the table from the scene's own
/// start posture, with no force on the pads, and the pads press on it once the
/// hand closes there.
#[test]
fn the_pads_pass_through_the_object_until_the_descent() {
    use nalgebra::{Rotation3, Vector3};
    use postgrasp::planning::Grasp;
    use postgrasp::spatial::Pose;
    let mut s = Setup::new(Scene::from_file(&repo("scenes/paper_friction.toml")).unwrap(), None).unwrap();
    let g = s.scene.grasps[4].clone();
    let quarter = Pose::from_parts(
        nalgebra::Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
    );
    let across = Grasp::new(0, "across".into(), g.object_from_grasp * quarter, s.scene.pregrasp_height);
    let dt = SimOptions::default().world.dt;
    s.q_start = s.approach(&across, 1.0 / dt, s.flow_options()).unwrap().q_grasp().to_vec();
    let task = &common::paper_tasks()[0];
    let r = simulate_run(&s, task, &g, &SimOptions::default()).unwrap();
    let descent = r.log.iter().position(|l| l.phase != 0);
    let descent = descent.unwrap_or_else(|| panic!("the run ended in the approach: {:?}", r.summary.status));
    let pressed = |l: &postgrasp::sim::StepLog| l.grip.as_ref().unwrap().pads.iter().map(|p| p.normal).sum::<f64>();
    let during_approach = r.log[..descent].iter().map(pressed).fold(0.0, f64::max);
    let start = s.scene.object.base_from_object.translation.vector;
    let moved = (r.log[descent - 1].base_from_object.translation.vector - start).norm();
    // The box settles on the table by itself: as far as from the scene's start posture.
    let usual = Setup::new(Scene::from_file(&repo("scenes/paper_friction.toml")).unwrap(), None).unwrap();
    let u = simulate_run(&usual, task, &g, &SimOptions::default()).unwrap();
    let u_descent = u.log.iter().position(|l| l.phase != 0).unwrap();
    let settled = (u.log[u_descent - 1].base_from_object.translation.vector - start).norm();
    let closed = pressed(&r.log[r.log.iter().position(|l| l.phase == 3).unwrap()]);
    eprintln!(
        "approach: pads {during_approach} N, box moved {moved:e} m ({settled:e} m from the scene's start); \
         at the task's start the pads press {closed} N"
    );
    assert_eq!(during_approach, 0.0);
    assert!((moved - settled).abs() <= 1e-9, "the approach moved the box by {moved} m, not {settled} m");
    assert!(closed > 10.0, "the pads press {closed} N");
}
