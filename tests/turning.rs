//! Motions that turn (issue 28): turning segments, the trapezoidal time law,
//! path files, and the direction of motion when the object turns, against
//! closed forms and finite differences.

mod common;

use common::{paper_setup, repo};
use nalgebra::{Point3, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6};
use postgrasp::planning::path_file::so3_rates;
use postgrasp::planning::{GraspPath, Task, TimeLaw};
use postgrasp::spatial::Pose;

/// A pose away from the identity, so no term hides behind a zero.
fn start_pose() -> Pose {
    Pose::from_parts(
        Translation3::new(0.6, 0.3, -0.1),
        UnitQuaternion::from_euler_angles(0.2, -0.3, 0.4).to_rotation_matrix(),
    )
}

const TURNING: &str = r#"
sample_rate = 100.0
[[segments]]
name = "lift"
translation = [0.0, 0.0, 0.1]
duration = 1.0
[[segments]]
name = "tilt"
rotation = { axis = [0.0, 1.0, 0.0], angle_deg = 100.0, pivot = [0.075, 0.0, 0.1] }
duration = 2.0
[[segments]]
name = "screw"
translation = [0.05, -0.1, -0.1]
rotation = { axis = [1.0, 1.0, 0.5], angle_deg = -60.0, pivot = [0.0, 0.2, -0.05] }
duration = 1.5
time_law = "cubic"
[[segments]]
name = "spin"
rotation = { axis = [0.0, 0.0, 1.0], angle_deg = 90.0 }
duration = 1.2
time_law = "trapezoidal"
accel_fraction = 0.2
"#;

/// `log(R_b R_aᵀ)`: the rotation from a to b as a vector, base axes.
fn turn_between(a: &Rotation3<f64>, b: &Rotation3<f64>) -> Vector3<f64> {
    postgrasp::spatial::log_so3((b * a.inverse()).matrix())
}

#[test]
fn a_turn_about_a_pivot_keeps_the_pivot_fixed() {
    let task = Task::from_toml(TURNING, "turning", "turning.toml").unwrap();
    let x0 = start_pose();
    let tilt_start = 1.0;
    let at_start = task.state(tilt_start, &x0).pose;
    let pivot_body = Point3::new(0.075, 0.0, 0.1);
    let pivot = at_start * pivot_body;
    for k in 0..=200 {
        let t = tilt_start + 2.0 * f64::from(k) / 200.0;
        let p = task.state(t, &x0).pose * pivot_body;
        assert!((p - pivot).norm() < 1e-12, "t = {t}: pivot moved {:e} m", (p - pivot).norm());
    }
    // The tilt turned the object by 100° about the base y axis.
    let end = task.state(3.0 - 1e-12, &x0).pose;
    let turned = turn_between(&at_start.rotation, &end.rotation);
    assert!((turned - Vector3::y() * 100f64.to_radians()).norm() < 1e-9, "{turned:?}");
    // The screw moves its pivot by its translation while turning about it.
    let screw0 = task.state(3.0, &x0).pose;
    let body = Point3::new(0.0, 0.2, -0.05);
    let (c0, c1) = (screw0 * body, task.state(4.5 - 1e-12, &x0).pose * body);
    assert!(((c1 - c0) - Vector3::new(0.05, -0.1, -0.1)).norm() < 1e-9);
}

#[test]
fn turning_twists_and_accelerations_equal_finite_differences_of_the_poses() {
    let task = Task::from_toml(TURNING, "turning", "turning.toml").unwrap();
    let setup = paper_setup(None);
    let grasp = &setup.scene.grasps[2];
    let mut object = setup.scene.object.clone();
    object.base_from_object = start_pose();
    let path = GraspPath::new(&task, &object, grasp.object_from_grasp);
    let h = 1e-5;
    let mut checked = 0;
    for k in 1..570 {
        let t = f64::from(k) * 0.01 + 0.003;
        // Not across a segment boundary (the cubic and trapezoidal laws' accelerations jump there).
        if [1.0, 3.0, 4.5, 5.7].iter().any(|b| (t - b).abs() < 3.0 * h) {
            continue;
        }
        let (a, w, b) = (path.at(t - h), path.at(t), path.at(t + h));
        for (pa, pb, twist, what) in [
            (a.base_from_grasp, b.base_from_grasp, w.twist, "grasp"),
            (a.base_from_object, b.base_from_object, w.object_twist, "object"),
        ] {
            let v = (pb.translation.vector - pa.translation.vector) / (2.0 * h);
            let om = turn_between(&pa.rotation, &pb.rotation) / (2.0 * h);
            let fd = Vector6::new(v.x, v.y, v.z, om.x, om.y, om.z);
            let scale = twist.norm().max(1e-3);
            assert!((fd - twist).norm() < 1e-7 * scale.max(1.0), "t = {t} {what}: twist {twist:?}, fd {fd:?}");
        }
        for (ta, tb, acc, what) in
            [(a.twist, b.twist, w.accel, "grasp"), (a.object_twist, b.object_twist, w.object_accel, "object")]
        {
            let fd = (tb - ta) / (2.0 * h);
            assert!((fd - acc).norm() < 1e-6 * acc.norm().max(1.0), "t = {t} {what}: accel {acc:?}, fd {fd:?}");
        }
        checked += 1;
    }
    assert!(checked > 500);
}

#[test]
fn the_trapezoidal_law_has_its_closed_form() {
    let (f, big_t) = (0.2, 2.0);
    let peak = 1.0 / (1.0 - f) / big_t;
    let law = TimeLaw::Trapezoidal;
    let (s1, v1, _) = law.eval_shaped(f, big_t, big_t);
    assert!((s1 - 1.0).abs() < 1e-15 && v1.abs() < 1e-15);
    // Constant speed 1/(1-f) (per T) between f and 1-f, s = v (τ - f/2).
    for tau in [0.2, 0.3, 0.5, 0.79] {
        let (s, v, a) = law.eval_shaped(f, tau * big_t, big_t);
        assert!((v - peak).abs() < 1e-14 && a == 0.0, "τ = {tau}");
        assert!((s - (tau - f / 2.0) / (1.0 - f)).abs() < 1e-14);
    }
    // Constant acceleration peak/(f T) at first, its velocity the integral of it.
    let (_, v, a) = law.eval_shaped(f, 0.1 * big_t, big_t);
    assert!((a - peak / (f * big_t)).abs() < 1e-12 && (v - a * 0.1 * big_t).abs() < 1e-14);
    // Velocity by finite differences of s everywhere off the jumps of the acceleration.
    for k in 1..200 {
        let t = f64::from(k) * big_t / 200.0 + 1e-4;
        let d = 1e-7;
        let fd = (law.eval_shaped(f, t + d, big_t).0 - law.eval_shaped(f, t - d, big_t).0) / (2.0 * d);
        assert!((fd - law.eval_shaped(f, t, big_t).1).abs() < 1e-7, "t = {t}");
    }
}

/// `R(t) = exp(r(t))` along a curve through small and large angles: `ω` and
/// `α` of [`so3_rates`] against finite differences of the rotation.
#[test]
fn so3_rates_equal_finite_differences() {
    let curves: [(Vector3<f64>, Vector3<f64>, Vector3<f64>); 3] = [
        (Vector3::new(0.01, -0.02, 0.005), Vector3::new(0.3, 0.1, -0.2), Vector3::new(-0.5, 0.2, 0.4)),
        (Vector3::new(1.2, -0.4, 0.3), Vector3::new(-0.2, 0.6, 0.1), Vector3::new(0.3, -0.1, 0.7)),
        (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.05, 0.02, -0.01), Vector3::new(0.01, 0.0, 0.02)),
    ];
    for (r0, r1, r2) in curves {
        let r = |t: f64| r0 + r1 * t + r2 * (t * t);
        let dr = |t: f64| r1 + r2 * (2.0 * t);
        let ddr = r2 * 2.0;
        for k in 0..=40 {
            let t = f64::from(k) * 0.05;
            let h = 1e-5;
            let (w, alpha) = so3_rates(&r(t), &dr(t), &ddr);
            let rot = |t: f64| Rotation3::new(r(t));
            let fd_w = turn_between(&rot(t - h), &rot(t + h)) / (2.0 * h);
            assert!((fd_w - w).norm() < 1e-8, "t = {t}: ω {w:?} fd {fd_w:?}");
            let wa = so3_rates(&r(t - h), &dr(t - h), &ddr).0;
            let wb = so3_rates(&r(t + h), &dr(t + h), &ddr).0;
            let fd_a = (wb - wa) / (2.0 * h);
            assert!((fd_a - alpha).norm() < 1e-7, "t = {t}: α {alpha:?} fd {fd_a:?}");
        }
    }
}

/// Task 1 as the shipped 200 Hz path file (tools/gen_paths.py, from the closed
/// form) gives task 1's metrics on all ten grasps.
#[test]
fn task1_as_a_path_file_reproduces_task1() {
    let setup = paper_setup(None);
    let segments = Task::from_file(&repo("tasks/task1.toml")).unwrap();
    let file = Task::from_file(&repo("tasks/task1_path.toml")).unwrap();
    assert_eq!(file.phases().iter().map(|p| p.name.as_str()).collect::<Vec<_>>(), ["lift", "move", "place"]);
    assert!((file.duration() - 6.0).abs() < 1e-12);
    // The file's rows are the segments' poses (an independent writer of the same motion).
    let x0 = setup.scene.object.base_from_object;
    let path = file.path.as_ref().unwrap();
    for &t in path.times.iter().step_by(7) {
        let (a, b) = (segments.state(t, &x0).pose, file.state(t, &x0).pose);
        assert!((a.translation.vector - b.translation.vector).norm() < 1e-10, "t = {t}");
    }
    let mut worst = 0.0f64;
    for g in &setup.scene.grasps {
        let a = postgrasp::pipeline::evaluate_run(&setup, &segments, g).unwrap();
        let b = postgrasp::pipeline::evaluate_run(&setup, &file, g).unwrap();
        assert_eq!(a.status, b.status, "grasp {}", g.number);
        let (ma, mb) = (a.metrics.unwrap(), b.metrics.unwrap());
        for (x, y, what) in [
            (ma.h_tov, mb.h_tov, "H_TOV"),
            (ma.h_tme, mb.h_tme, "H_TME"),
            (ma.h_tem, mb.h_tem, "H_TEM"),
            (ma.l2_tov, mb.l2_tov, "L2_TOV"),
            (ma.l2_tem, mb.l2_tem, "L2_TEM"),
        ] {
            let rel = (x - y).abs() / x.abs();
            worst = worst.max(rel);
            assert!(rel <= 1e-5, "grasp {} {what}: segments {x}, path file {y} ({rel:e} relative)", g.number);
        }
    }
    eprintln!("task 1 from its path file: worst relative metric difference {worst:e}");
}

/// A clamped cubic spline reproduces a cubic with zero end slopes exactly, at
/// any sampling: a file sampling the cubic time law of a turning segment
/// (rotation about a fixed axis: its rotation vector is `axis·θ(t)`) gives that
/// segment's pose, twist and acceleration.
#[test]
fn a_path_file_of_a_cubic_segment_is_that_segment() {
    let seg = Task::from_toml(
        "sample_rate = 50.0\n[[segments]]\nname = \"go\"\ntranslation = [0.1, -0.05, 0.2]\nrotation = { axis = [0.3, -0.2, 0.9], angle_deg = 70.0 }\nduration = 2.0\ntime_law = \"cubic\"\n",
        "seg",
        "seg.toml",
    )
    .unwrap();
    let x0 = start_pose();
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("t,x,y,z,qx,qy,qz,qw\n");
    let mut t = 0.0;
    let mut k = 0u32;
    loop {
        let p = seg.state(t, &x0).pose;
        let q = UnitQuaternion::from_rotation_matrix(&p.rotation);
        let v = p.translation.vector;
        csv.push_str(&format!(
            "{t:.17},{:.17},{:.17},{:.17},{:.17},{:.17},{:.17},{:.17}\n",
            v.x, v.y, v.z, q.i, q.j, q.k, q.w
        ));
        if t >= 2.0 {
            break;
        }
        k += 1;
        // Irregular steps between 10 and 30 ms.
        t = (t + 0.01 + 0.02 * f64::from((k * 7919) % 13) / 13.0).min(2.0);
    }
    std::fs::write(dir.path().join("cubic.csv"), csv).unwrap();
    let toml = "sample_rate = 50.0\npath = \"cubic.csv\"\n";
    std::fs::write(dir.path().join("cubic.toml"), toml).unwrap();
    let file = Task::from_file(&dir.path().join("cubic.toml")).unwrap();
    for k in 0..=97 {
        let t = 2.0 * f64::from(k) / 97.0;
        let (a, b) = (seg.state(t, &x0), file.state(t, &x0));
        let dp = (a.pose.translation.vector - b.pose.translation.vector).norm();
        let dr = postgrasp::spatial::log_so3((a.pose.rotation * b.pose.rotation.inverse()).matrix()).norm();
        assert!(dp < 1e-12 && dr < 1e-12, "t = {t}: pose differs by {dp:e} m, {dr:e} rad");
        assert!((a.twist - b.twist).norm() < 1e-11, "t = {t}: twist {:?} vs {:?}", a.twist, b.twist);
        assert!((a.accel - b.accel).norm() < 1e-10, "t = {t}: accel {:?} vs {:?}", a.accel, b.accel);
    }
}

/// A planar 3R arm (joints about z), its mass matrix, Jacobian and the metrics
/// along a direction in closed form.
mod planar {
    use nalgebra::{Matrix3, Vector3};
    use postgrasp::model::{Chain, ChainOptions, RobotTree};

    pub const L: [f64; 3] = [0.5, 0.4, 0.2];
    pub const M: [f64; 3] = [2.0, 1.5, 0.8];
    pub const IZZ: [f64; 3] = [0.05, 0.03, 0.01];

    pub fn chain() -> Chain {
        let link = |i: usize| {
            format!(
                r#"<link name="l{i}"><inertial><origin xyz="{} 0 0"/><mass value="{}"/><inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial></link>"#,
                L[i] / 2.0,
                M[i],
                IZZ[i],
                IZZ[i],
                IZZ[i]
            )
        };
        let joint = |i: usize, x: f64| {
            format!(
                r#"<joint name="j{i}" type="revolute"><parent link="{}"/><child link="l{i}"/><origin xyz="{x} 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>"#,
                if i == 0 { "base".to_string() } else { format!("l{}", i - 1) }
            )
        };
        let urdf = format!(
            r#"<robot name="planar3"><link name="base"/>{}{}{}<link name="tip"/>{}{}{}<joint name="tip_fixed" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="{} 0 0"/></joint></robot>"#,
            link(0),
            link(1),
            link(2),
            joint(0, 0.0),
            joint(1, L[0]),
            joint(2, L[1]),
            L[2]
        );
        let tree = RobotTree::from_urdf_str(&urdf, "planar3.urdf").unwrap();
        Chain::new(&tree, "base", "tip", &ChainOptions::default()).unwrap().with_gravity(Vector3::zeros())
    }

    /// Joint positions (the base's and the next two) and the tip, in the plane.
    fn points(q: &[f64]) -> [Vector3<f64>; 4] {
        let mut p = [Vector3::zeros(); 4];
        let mut a = 0.0;
        for i in 0..3 {
            a += q[i];
            p[i + 1] = p[i] + Vector3::new(a.cos(), a.sin(), 0.0) * L[i];
        }
        p
    }

    /// The planar Jacobian `(v_x, v_y, ω_z)` of the point `x` on link `k`.
    fn jacobian_of(q: &[f64], x: &Vector3<f64>, k: usize) -> Matrix3<f64> {
        let p = points(q);
        Matrix3::from_fn(|r, c| {
            if c > k {
                return 0.0;
            }
            let d = x - p[c];
            [-d.y, d.x, 1.0][r]
        })
    }

    /// The tip's planar Jacobian.
    pub fn jacobian(q: &[f64]) -> Matrix3<f64> {
        jacobian_of(q, &points(q)[3], 2)
    }

    /// `M = Σ m_k J_ckᵀ J_ck + I_k J_ωkᵀ J_ωk` over the links' CoMs.
    pub fn mass_matrix(q: &[f64]) -> Matrix3<f64> {
        let p = points(q);
        let mut m = Matrix3::zeros();
        for k in 0..3 {
            let c = (p[k] + p[k + 1]) / 2.0;
            let j = jacobian_of(q, &c, k);
            let jv = j.fixed_rows::<2>(0).into_owned();
            let jw = j.fixed_rows::<1>(2).into_owned();
            m += jv.transpose() * jv * M[k] + jw.transpose() * jw * IZZ[k];
        }
        m
    }
}

/// Where the object turns about its CoM and the grasp is at the CoM, the
/// direction is `[0; axis/L]`: `a² = L² / (e_ωᵀ(JJᵀ)⁻¹e_ω)` and
/// `m_e = L² / (e_ωᵀ J M⁻¹ Jᵀ e_ω)`; with the grasp offset by r it is
/// `[ẑ×r; ẑ] / √(|r|² + L²)`. At rest (the turn's first waypoint) it is the
/// same as mid-turn. Checked on a planar 3R arm against closed forms.
#[test]
fn the_direction_of_a_turn_on_a_planar_arm() {
    use postgrasp::metrics::waypoint_scalars;
    let chain = planar::chain();
    let frame = chain.frame_id("tip").unwrap();
    let mut data = postgrasp::Data::new(&chain);
    let l = 0.12;
    let task = Task::from_toml(
        &format!("sample_rate = 50.0\nturn_length = {l}\n[[segments]]\nname = \"spin\"\nrotation = {{ axis = [0.0, 0.0, 1.0], angle_deg = 90.0 }}\nduration = 2.0\n"),
        "spin",
        "spin.toml",
    )
    .unwrap();
    let object = postgrasp::model::ObjectSpec {
        solid: postgrasp::model::Solid::Box { size: Vector3::new(0.1, 0.2, 0.3) },
        com: Vector3::zeros(),
        size: Vector3::new(0.1, 0.2, 0.3),
        mass: 0.5,
        inertia_com: nalgebra::Matrix3::from_diagonal(&Vector3::new(0.005, 0.004, 0.003)),
        base_from_object: Pose::from_parts(Translation3::new(0.7, 0.3, 0.0), Rotation3::identity()),
    };
    let q = [0.3, 0.9, -0.7];
    let jp = planar::jacobian(&q);
    let mp = planar::mass_matrix(&q);
    let a_inv = (jp * jp.transpose()).try_inverse().unwrap();
    let li = jp * mp.try_inverse().unwrap() * jp.transpose();
    for r in [Vector3::zeros(), Vector3::new(0.04, -0.03, 0.0)] {
        let grasp = Pose::from_parts(Translation3::from(r), Rotation3::identity());
        let path = GraspPath::new(&task, &object, grasp);
        assert_eq!(path.turn_length, l);
        for t in [0.0, 0.7, 1.0] {
            let w = path.at(t);
            // In base axes the offset turns with the object.
            let r_now = w.base_from_grasp.translation.vector - w.base_from_object.translation.vector;
            let n = (r_now.norm_squared() + l * l).sqrt();
            let want = Vector6::new(-r_now.y, r_now.x, 0.0, 0.0, 0.0, 1.0) / n;
            assert!((w.direction - want).norm() < 1e-12, "t = {t}, r = {r:?}: {:?} vs {want:?}", w.direction);
            let up = Vector3::new(want[0], want[1], want[5]);
            let a2 = 1.0 / (up.transpose() * a_inv * up)[0];
            let me = 1.0 / (up.transpose() * li * up)[0];
            let s = waypoint_scalars(&chain, &mut data, &q, &[0.0; 3], &[0.0; 3], frame, &w.direction);
            assert!((s.tov_a2 - a2).abs() <= 1e-9 * a2, "a² {} vs {a2}", s.tov_a2);
            assert!((s.effective_mass - me).abs() <= 1e-9 * me, "m_e {} vs {me}", s.effective_mass);
            if r == Vector3::zeros() {
                // A pure turn: the rotational effective inertia 1/(Λ⁻¹)_ωω over L².
                assert!((s.effective_mass - l * l / li[(2, 2)]).abs() <= 1e-9 * me);
            }
        }
    }
    // The default turn length is the object's radius of gyration, √(tr I / 2m).
    let no_l =
        Task::from_toml(&task.source_text.replace(&format!("turn_length = {l}\n"), ""), "spin", "spin.toml").unwrap();
    let path = GraspPath::new(&no_l, &object, Pose::identity());
    let want = ((0.005 + 0.004 + 0.003) / (2.0 * 0.5f64)).sqrt();
    assert!((path.turn_length - want).abs() < 1e-15, "{} vs {want}", path.turn_length);
}

/// Bad path files: exit 2, the file and the row named, no panic, nothing written.
#[test]
fn bad_path_files_are_refused_with_their_row() {
    let good = |t: f64| format!("{t},0.0,0.0,{},0,0,0,1", 0.01 * t);
    let rows = |n: usize| (0..n).map(|k| good(0.1 * k as f64)).collect::<Vec<_>>();
    let with = |k: usize, row: &str| {
        let mut r = rows(8);
        r[k] = row.to_string();
        r.join("\n")
    };
    let header = "t,x,y,z,qx,qy,qz,qw";
    let cases: Vec<(String, Vec<&str>)> = vec![
        (with(3, "0.2,0,0,0.002,0,0,0,1"), vec!["row 5", "does not increase"]),
        (with(4, "0.4,NaN,0,0.004,0,0,0,1"), vec!["row 6", "x = NaN"]),
        (with(2, "0.2,0,0,0.002,0,0,0,1.2"), vec!["row 4", "length 1.2", "not 1"]),
        (with(5, "0.5,0.9,0,0.005,0,0,0,1"), vec!["row 7", "max_speed"]),
        (with(5, "0.5,0,0,0.005,0.7071068,0,0,0.7071068"), vec!["row 7", "max_turn_rate"]),
        (with(1, "0.1,0,0,abc,0,0,0,1"), vec!["row 3", "z = 'abc' is not a number"]),
        (rows(3).join("\n"), vec!["3 rows", "at least 4"]),
    ];
    for (i, (body, expect)) in cases.iter().enumerate() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("demo.csv"), format!("{header}\n{body}\n")).unwrap();
        let task = dir.path().join("demo.toml");
        std::fs::write(&task, "sample_rate = 50.0\npath = \"demo.csv\"\n").unwrap();
        let out = dir.path().join("out");
        let o =
            common::bin().args(["evaluate", "--quiet", "--task"]).arg(&task).arg("--out").arg(&out).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "case {i}: {stderr}");
        assert!(!stderr.contains("panicked") && stderr.contains("demo.csv"), "case {i}: {stderr}");
        for e in expect {
            assert!(stderr.contains(e), "case {i}: lacks '{e}': {stderr}");
        }
        assert!(!out.exists(), "case {i}: wrote {}", out.display());
    }
    // A relative file starts at the grasp; a task has segments or a path.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("r.csv"), format!("{header}\n{}\n", with(0, "0,0.1,0,0,0,0,0,1"))).unwrap();
    std::fs::write(dir.path().join("r.toml"), "sample_rate = 50.0\npath = \"r.csv\"\nrelative = true\n").unwrap();
    let err = Task::from_file(&dir.path().join("r.toml")).unwrap_err().to_string();
    assert!(err.contains("row 2") && err.contains("relative path starts at the grasp"), "{err}");
    // An absolute file starts where the scene's object stands.
    std::fs::write(dir.path().join("a.toml"), "sample_rate = 50.0\npath = \"r.csv\"\n").unwrap();
    let abs = Task::from_file(&dir.path().join("a.toml")).unwrap();
    let at = Pose::from_parts(Translation3::new(0.1, 0.0, 0.0), Rotation3::identity());
    abs.check_start(&at, "s.toml").unwrap();
    let err = abs.check_start(&Pose::identity(), "s.toml").unwrap_err().to_string();
    assert!(err.contains("'r.csv' starts at (0.1000, 0.0000, 0.0000) m, 0.1000 m") && err.contains("s.toml"), "{err}");
    let both = "sample_rate = 50.0\npath = \"r.csv\"\n[[segments]]\nname = \"a\"\ntranslation = [0.0, 0.0, 0.1]\nduration = 1.0\n";
    std::fs::write(dir.path().join("b.toml"), both).unwrap();
    let err = Task::from_file(&dir.path().join("b.toml")).unwrap_err().to_string();
    assert!(err.contains("segments or a path, not both"), "{err}");
    let err = Task::from_toml("sample_rate = 50.0\n[[segments]]\nname = \"a\"\ntranslation = [0.0, 0.0, 0.1]\nduration = 1.0\naccel_fraction = 0.3\n", "a", "a.toml").unwrap_err().to_string();
    assert!(err.contains("segments[0].accel_fraction") && err.contains("\"trapezoidal\" only"), "{err}");
    let err = Task::from_toml("sample_rate = 50.0\n[[segments]]\nname = \"a\"\nrotation = { axis = [0.0, 0.0, 0.0], angle_deg = 10.0 }\nduration = 1.0\n", "a", "a.toml").unwrap_err().to_string();
    assert!(err.contains("segments[0].rotation.axis") && err.contains("is zero"), "{err}");
}

/// `simulate` on the turning tasks (the Panda's scene, the shipped pour, the
/// demonstrated pour from its file and the hand-over), two grasps each: the
/// tolerances of the paper's tasks in `tests/simulation.rs` (tracking ≤ 1e-4 rad,
/// object on its path and placed within 1 mm), the torque difference relative
/// ≤ 1e-3 on the joints that carry ≥ 1 N·m RMS and ≤ 5e-3 N·m RMS on the others
/// (joint 1, about the vertical, carries 0.2-0.4 N·m in a pour, and the replay
/// residual of rapier's first-order Coriolis term is a few 1e-3 N·m at these
/// speeds: docs/simulation.md).
#[test]
fn turning_tasks_are_tracked_in_the_simulation() {
    use postgrasp::sim::{simulate_run, SimOptions, SimStatus};
    let s = postgrasp::pipeline::Setup::new(
        postgrasp::planning::Scene::from_file(&repo("scenes/panda.toml")).unwrap(),
        None,
    )
    .unwrap();
    for name in ["pour", "pour_demo", "handover"] {
        let task = Task::from_file(&repo(&format!("tasks/{name}.toml"))).unwrap();
        assert!(task.turns());
        for g in [1, 10] {
            let r = simulate_run(&s, &task, &s.scene.grasps[g - 1], &SimOptions::default()).unwrap().summary;
            let ctx = format!("panda: {name} grasp {g}");
            assert_eq!(r.status, SimStatus::Ok, "{ctx}");
            assert_eq!(r.saturation_steps, 0, "{ctx}");
            assert!(r.max_tracking_error <= 1e-4, "{ctx}: tracking {:e}", r.max_tracking_error);
            assert!(r.max_object_error <= 1e-3, "{ctx}: object left its path by {:e} m", r.max_object_error);
            assert!(r.final_object_error <= 1e-3, "{ctx}: placed {:e} m from target", r.final_object_error);
            for (j, (rel, abs)) in r.rel_rms_tau_diff.iter().zip(&r.rms_tau_diff).enumerate() {
                let rms_tau = abs / rel.max(1e-300);
                if rms_tau >= 1.0 {
                    assert!(*rel <= 1e-3, "{ctx}: joint {j} relative RMS torque difference {rel:e}");
                } else {
                    assert!(*abs <= 5e-3, "{ctx}: joint {j} RMS torque difference {abs:e} N·m");
                }
            }
        }
    }
}

/// Inverse dynamics with the object's angular acceleration, against Pinocchio
/// (tools/pinocchio_turning.py: the maker's Panda URDF with the box as a body
/// on the hand, at the joint states of `tasks/pour.toml`, grasp 4): postgrasp's
/// RNEA of arm + box equals Pinocchio's to 1e-9, and the box's acceleration
/// and angular acceleration that Pinocchio's kinematics gives from (q, v, a)
/// equal the task's closed-form turning motion (the IK realises the turn).
#[test]
fn a_turning_path_against_pinocchio() {
    let fixture: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo("tests/fixtures/pinocchio_pour.json")).unwrap()).unwrap();
    let setup = postgrasp::pipeline::Setup::new(
        postgrasp::planning::Scene::from_file(&repo("scenes/panda.toml")).unwrap(),
        None,
    )
    .unwrap();
    let task = Task::from_file(&repo("tasks/pour.toml")).unwrap();
    let grasp = &setup.scene.grasps[fixture["grasp"].as_u64().unwrap() as usize - 1];
    let loaded = setup.loaded_chain(grasp).unwrap();
    let names: Vec<String> =
        fixture["joints"].as_array().unwrap().iter().map(|j| j.as_str().unwrap().to_string()).collect();
    assert_eq!(loaded.joint_names(), names);
    let mut data = postgrasp::Data::new(&loaded);
    // The fixture's states are today's run (else: regenerate it, as its script says).
    let run = postgrasp::pipeline::evaluate_run(&setup, &task, grasp).unwrap();
    let path = GraspPath::new(&task, &setup.scene.object, grasp.object_from_grasp);
    let (mut worst_tau, mut worst_acc, mut turning) = (0.0f64, 0.0f64, 0);
    for c in fixture["cases"].as_array().unwrap() {
        let k = c["waypoint"].as_u64().unwrap() as usize;
        let (q, v, a) = (common::json_f64s(&c["q"]), common::json_f64s(&c["v"]), common::json_f64s(&c["a"]));
        assert!(common::rel_err(&run.waypoints[k].q, &q) < 1e-9, "waypoint {k}: the fixture is stale");
        let tau = postgrasp::dynamics::rnea(&loaded, &mut data, &q, &v, &a).clone();
        let e = common::rel_err(tau.as_slice(), &common::json_f64s(&c["tau"]));
        worst_tau = worst_tau.max(e);
        assert!(e <= 1e-9, "waypoint {k}: τ differs from Pinocchio's by {e:e}");
        let w = path.at(c["t"].as_f64().unwrap());
        let pin_acc = Vector6::from_column_slice(&common::json_f64s(&c["object_accel"]));
        let e = (pin_acc - w.object_accel).norm();
        worst_acc = worst_acc.max(e);
        assert!(
            e <= 1e-8 * w.object_accel.norm().max(1.0),
            "waypoint {k}: box accel {pin_acc:?} vs path {:?}",
            w.object_accel
        );
        if w.object_accel.fixed_rows::<3>(3).norm() > 0.1 {
            turning += 1;
        }
    }
    assert!(turning >= 10, "only {turning} states turn the box");
    eprintln!("pour grasp 4 vs Pinocchio: τ {worst_tau:e} relative, box acceleration {worst_acc:e}");
}
