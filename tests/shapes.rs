//! Objects of other shapes than a box (issue 27): mass properties against
//! closed forms (not against parry3d's own method), the mesh checks, a box
//! given as a mesh against the box, and a cylinder standing, evaluated and
//! simulated.

mod common;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};
use postgrasp::engine::solid::volume_properties;
use postgrasp::model::{Solid, TriMesh};
use postgrasp::pipeline::{evaluate_run, Setup};
use postgrasp::planning::{Grasp, Scene};
use postgrasp::spatial::Pose;

fn rel(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// A cylinder's and a sphere's volume and inertia equal their closed forms.
#[test]
fn cylinder_and_sphere_mass_properties_are_their_closed_forms() {
    let (r, l) = (0.033, 0.121);
    let v = volume_properties(&Solid::Cylinder { radius: r, length: l });
    let m = 0.37;
    let i = v.inertia_com(m);
    assert!((v.volume - PI * r * r * l).abs() <= 1e-12 * v.volume);
    let across = m * (3.0 * r * r + l * l) / 12.0;
    let axial = m * r * r / 2.0;
    assert!(rel(&i, &Matrix3::from_diagonal(&Vector3::new(across, across, axial))) < 1e-12, "{i}");
    assert_eq!(v.com, Vector3::zeros());
    let v = volume_properties(&Solid::Sphere { radius: r });
    let i = v.inertia_com(m);
    assert!((v.volume - 4.0 / 3.0 * PI * r.powi(3)).abs() <= 1e-12 * v.volume);
    assert!(rel(&i, &Matrix3::from_diagonal_element(0.4 * m * r * r)) < 1e-12, "{i}");
}

/// A closed prism over a regular `n`-gon of circumradius `radius`, `height`
/// along z, centred; outward triangles.
fn prism(n: usize, radius: f64, height: f64) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let mut p = Vec::new();
    for z in [-height / 2.0, height / 2.0] {
        for k in 0..n {
            let a = 2.0 * PI * k as f64 / n as f64;
            p.push([radius * a.cos(), radius * a.sin(), z]);
        }
    }
    p.push([0.0, 0.0, -height / 2.0]);
    p.push([0.0, 0.0, height / 2.0]);
    let (bottom, top) = (2 * n, 2 * n + 1);
    let mut t = Vec::new();
    for k in 0..n {
        let j = (k + 1) % n;
        t.push([bottom, j, k]);
        t.push([top, n + k, n + j]);
        t.push([k, j, n + j]);
        t.push([k, n + j, n + k]);
    }
    (p, t)
}

/// A box of `size` as its 12 triangles, outward.
fn box_mesh(size: [f64; 3]) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let h = size.map(|s| s / 2.0);
    let p: Vec<[f64; 3]> = (0..8)
        .map(|k| {
            [
                if k & 1 == 0 { -h[0] } else { h[0] },
                if k & 2 == 0 { -h[1] } else { h[1] },
                if k & 4 == 0 { -h[2] } else { h[2] },
            ]
        })
        .collect();
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let t = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
    (p, t)
}

fn write_obj(path: &Path, p: &[[f64; 3]], t: &[[usize; 3]]) {
    let mut s = String::from("# written by tests/shapes.rs\n");
    for v in p {
        s.push_str(&format!("v {:?} {:?} {:?}\n", v[0], v[1], v[2]));
    }
    for f in t {
        s.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
    }
    std::fs::write(path, s).unwrap();
}

fn mesh(p: &[[f64; 3]], t: &[[usize; 3]]) -> TriMesh {
    TriMesh::from_parts(Path::new("test.obj"), p, t, 1.0).unwrap()
}

/// A mesh's volume, centre and inertia equal the closed forms of the solids
/// it represents exactly: a box, a hexagonal and a 7-sided prism, and an
/// offset, rotated copy (centre moved, inertia turned).
#[test]
fn mesh_mass_properties_are_the_closed_forms_of_the_solids_they_are() {
    let m = 1.3;
    let (a, b, c) = (0.15, 0.5, 0.2);
    let (p, t) = box_mesh([a, b, c]);
    let v = volume_properties(&Solid::Mesh(mesh(&p, &t)));
    assert!((v.volume - a * b * c).abs() < 1e-9 * a * b * c);
    assert!(v.com.norm() < 1e-12);
    let closed = Matrix3::from_diagonal(&Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b)) * (m / 12.0);
    assert!(rel(&v.inertia_com(m), &closed) < 1e-9, "{}", v.inertia_com(m));
    for n in [6, 7] {
        let (r, h) = (0.04, 0.11);
        let (p, t) = prism(n, r, h);
        let v = volume_properties(&Solid::Mesh(mesh(&p, &t)));
        let volume = n as f64 / 2.0 * r * r * (2.0 * PI / n as f64).sin() * h;
        assert!((v.volume - volume).abs() < 1e-9 * volume, "n = {n}: {} vs {volume}", v.volume);
        let polar = m * r * r * (1.0 + 2.0 * (PI / n as f64).cos().powi(2)) / 6.0;
        let closed = Matrix3::from_diagonal(&Vector3::new(
            polar / 2.0 + m * h * h / 12.0,
            polar / 2.0 + m * h * h / 12.0,
            polar,
        ));
        assert!(rel(&v.inertia_com(m), &closed) < 1e-9, "n = {n}: {} vs {closed}", v.inertia_com(m));
        // The same prism turned and moved.
        let rot = Rotation3::from_euler_angles(0.3, -0.7, 1.1);
        let shift = Vector3::new(0.2, -0.05, 0.31);
        let moved: Vec<[f64; 3]> = p.iter().map(|q| (rot * Vector3::from(*q) + shift).into()).collect();
        let w = volume_properties(&Solid::Mesh(mesh(&moved, &t)));
        assert!((w.volume - volume).abs() < 1e-9 * volume);
        assert!((w.com - shift).norm() < 1e-9 * shift.norm(), "{}", w.com);
        let turned = rot.matrix() * closed * rot.matrix().transpose();
        assert!(rel(&w.inertia_com(m), &turned) < 1e-9, "{} vs {turned}", w.inertia_com(m));
    }
}

/// Every fault of a mesh is named, with the file and, for a bad edge, where it is.
#[test]
fn a_mesh_that_bounds_no_solid_is_refused_with_its_fault() {
    let (p, t) = box_mesh([0.1, 0.2, 0.3]);
    let err = |p: &[[f64; 3]], t: &[[usize; 3]]| {
        TriMesh::from_parts(Path::new("cup.obj"), p, t, 1.0).expect_err("refused").to_string()
    };
    let e = err(&p, &t[1..]);
    assert!(e.contains("cup.obj") && e.contains("hole") && e.contains("edge"), "{e}");
    let mut flipped = t.clone();
    flipped[3] = [t[3][0], t[3][2], t[3][1]];
    let e = err(&p, &flipped);
    assert!(e.contains("same way"), "{e}");
    let inward: Vec<[usize; 3]> = t.iter().map(|f| [f[0], f[2], f[1]]).collect();
    let e = err(&p, &inward);
    assert!(e.contains("face inward"), "{e}");
    let mut degenerate = t.clone();
    degenerate[0] = [0, 0, 1];
    assert!(err(&p, &degenerate).contains("degenerate"));
    let mut nan = p.clone();
    nan[2][1] = f64::NAN;
    let e = err(&nan, &t);
    assert!(e.contains("vertex 3") && e.contains("not finite"), "{e}");
    // Two triangles back to back: closed, but no volume.
    let e = err(&p[..3], &[[0, 1, 2], [0, 2, 1]]);
    assert!(e.contains("no volume"), "{e}");
    assert!(err(&p, &[]).contains("no triangles"));
    // Two closed boxes that run through each other: every edge is fine, the surface crosses itself.
    let (q, u) = box_mesh([0.1, 0.1, 0.1]);
    let shifted: Vec<[f64; 3]> = q.iter().map(|v| [v[0] + 0.05, v[1] + 0.02, v[2] + 0.01]).collect();
    let mut both = q.clone();
    both.extend(shifted);
    let tris: Vec<[usize; 3]> = u.iter().copied().chain(u.iter().map(|t| t.map(|i| i + 8))).collect();
    let m = TriMesh::from_parts(Path::new("two.obj"), &both, &tris, 1.0).unwrap();
    let crossing = postgrasp::engine::solid::crossing_triangles(&m, 1000).unwrap();
    assert!(crossing.is_some(), "two boxes through each other");
    assert_eq!(postgrasp::engine::solid::crossing_triangles(&m, 0), Err(0), "the budget is kept");
    assert_eq!(postgrasp::engine::solid::crossing_triangles(&mesh(&p, &t), 1000), Ok(None));
    let dir = tempfile::tempdir().unwrap();
    write_obj(&dir.path().join("two.obj"), &both, &tris);
    let scene = scene_with(
        dir.path(),
        "shape = \"mesh\"\nmesh = \"two.obj\"\nmass = 0.3\nposition = [0.68, 0.46, -0.15]",
        PAPER_GRASPS_AS_LINE,
    );
    let out = dir.path().join("out");
    let o = common::bin().args(["evaluate", "--scene"]).arg(&scene).arg("--out").arg(&out).output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("two.obj") && e.contains("cross each other"), "{e}");
    assert!(!out.exists(), "wrote {}", out.display());
    // The size bound.
    let f = dir.path().join("big.obj");
    write_obj(&f, &p, &t);
    let e = TriMesh::from_file(&f, 1.0, 11).err().unwrap().to_string();
    assert!(e.contains("12 triangles") && e.contains("--allow-large"), "{e}");
    assert!(TriMesh::from_file(&f, 1.0, 12).is_ok());
}

/// The paper's scene with its `[object]` and `[grasps]` tables replaced.
fn scene_with(dir: &Path, object: &str, grasps: &str) -> PathBuf {
    common::rewritten_scene(dir, "paper.toml", None, |text| {
        let mut out = String::new();
        let mut skip = false;
        for line in text.lines() {
            if line.starts_with('[') {
                skip = line.starts_with("[object]") || line.starts_with("[grasps]") || line.starts_with("[checks]");
                if line.starts_with("[object]") {
                    out.push_str(&format!("[object]\n{object}\n"));
                }
                if line.starts_with("[grasps]") {
                    out.push_str(&format!("[grasps]\n{grasps}\n"));
                }
            }
            if !skip {
                out.push_str(line);
                out.push('\n');
            }
        }
        out
    })
}

const PAPER_GRASPS_AS_LINE: &str = "count = 10\nfirst = [0.0, -0.22, 0.05]\nlast = [0.0, 0.22, 0.05]\n\
    rpy = [3.141592653589793, 0.0, 1.5707963267948966]\npregrasp_height = 0.15";

/// The paper's scene with its box given as a 12-triangle OBJ file written into `dir`.
fn paper_box_as_mesh(dir: &Path) -> Setup {
    let (p, t) = box_mesh([0.15, 0.5, 0.2]);
    write_obj(&dir.join("cuboid.obj"), &p, &t);
    let object = "shape = \"mesh\"\nmesh = \"cuboid.obj\"\nmass = 0.4\nposition = [0.68, 0.46, -0.10]";
    Setup::new(Scene::from_file(&scene_with(dir, object, PAPER_GRASPS_AS_LINE)).unwrap(), None).unwrap()
}

/// The paper's box given as a 12-triangle OBJ file (its inertia from the mesh
/// by parry3d, the box's by the closed form) gives the paper scene's metrics
/// for all 30 runs to 1e-9 relative.
#[test]
fn a_box_as_a_mesh_gives_the_box_s_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let mesh_setup = paper_box_as_mesh(dir.path());
    let box_setup = common::paper_setup(None);
    assert!(rel(&mesh_setup.scene.object.inertia_com, &box_setup.scene.object.inertia_com) < 1e-12);
    let mut worst = 0.0f64;
    for task in common::paper_tasks() {
        for (gm, gb) in mesh_setup.scene.grasps.iter().zip(&box_setup.scene.grasps) {
            let (a, b) = (evaluate_run(&mesh_setup, &task, gm).unwrap(), evaluate_run(&box_setup, &task, gb).unwrap());
            assert_eq!(a.status, b.status);
            let (Some(a), Some(b)) = (a.metrics, b.metrics) else { continue };
            for (x, y) in [(a.h_tov, b.h_tov), (a.h_tme, b.h_tme), (a.h_tem, b.h_tem)] {
                worst = worst.max((x - y).abs() / y.abs());
            }
        }
    }
    assert!(worst < 1e-9, "largest relative difference {worst:e}");
}

/// The pads' contact from the real geometry (`Setup::pad_patch`: lines along
/// the closing axis over the pads, edges by bisection) against closed forms.
/// On the paper's box given as a 12-triangle mesh, the box's own patch (the
/// pads' overlap with its faces by slab intersection), at the paper's grasps
/// and at grasps whose pads overhang the box's end and top, to 1e-9 m; on a
/// standing cylinder grasped from above, a line along its side of the pads'
/// length on it, across it no wider than the band within 1 µm of the pad
/// (2 √(2 r · 1 µm)); on a lying one, a line of the finger's width along its
/// axis; on a sphere, a point (that band both ways). The width between the pads
/// is the solid's (2 r) in each case.
#[test]
fn the_pads_contact_is_a_face_a_line_or_a_point_as_the_geometry_says() {
    let dir = tempfile::tempdir().unwrap();
    let mesh_setup = paper_box_as_mesh(dir.path());
    let box_setup = common::paper_setup(None);
    let turn = Rotation3::from_euler_angles(PI, 0.0, PI / 2.0);
    let mut grasps: Vec<Grasp> = box_setup.scene.grasps.clone();
    // Pads past the box's end (y = 0.24 + 0.021 > 0.25) and deep enough that they end above its top.
    for (k, at) in [[0.0, 0.24, 0.05], [0.0, -0.245, 0.09], [0.0, 0.1, -0.02]].iter().enumerate() {
        let pose = Pose::from_parts(Translation3::new(at[0], at[1], at[2]), turn);
        grasps.push(Grasp::new(20 + k, format!("edge {k}"), pose, 0.15));
    }
    for g in &grasps {
        let want = box_setup.pad_patch(g).unwrap();
        let got = mesh_setup.pad_patch(g).unwrap();
        let d = [got.width - want.width, got.side_x - want.side_x, got.side_z - want.side_z];
        assert!(d.iter().all(|x| x.abs() < 1e-9), "{}: {got:?} vs the box's {want:?}", g.label);
        assert!((got.centre - want.centre).norm() < 1e-9, "{}: {got:?} vs the box's {want:?}", g.label);
    }
    assert!(grasps.iter().any(|g| box_setup.pad_patch(g).unwrap().side_x < 0.042 - 1e-3), "a pad overhangs the end");
    // The can (r = 0.033 m, 0.122 m long) from above at its grasps: a line along the pads' length on it.
    let can = Setup::new(Scene::from_file(&common::repo("scenes/can.toml")).unwrap(), None).unwrap();
    let (r, half) = (0.033, 0.061);
    let band = |radius: f64| 2.0 * (2.0 * radius * 1e-6f64).sqrt();
    let g = &can.scene.gripper;
    for grasp in &can.scene.grasps {
        let depth = grasp.object_from_grasp.translation.z;
        let p = can.pad_patch(grasp).unwrap();
        // Tool z runs down the can: its top at -(half - depth), the pads from tip - length to tip.
        let (z0, z1) = ((g.finger_tip - g.finger[2]).max(-(half - depth)), g.finger_tip.min(half + depth));
        assert!((p.width - 2.0 * r).abs() < 1e-9 && (p.side_z - (z1 - z0)).abs() < 1e-9, "{p:?}");
        assert!(p.side_x <= band(r) * 1.01 && p.side_x > 0.0, "{p:?}: wider than a line");
        assert!((p.centre - Vector3::new(0.0, 0.0, (z0 + z1) / 2.0)).norm() < 1e-7, "{p:?}");
    }
    // Lying: tool x along the can's axis, 0.02 m off its middle; the pads' whole width on it.
    let lying = Rotation3::from_matrix_unchecked(Matrix3::new(0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0));
    let grasp = Grasp::new(1, "lying".into(), Pose::from_parts(Translation3::new(0.0, 0.0, 0.02), lying), 0.15);
    let p = can.pad_patch(&grasp).unwrap();
    assert!((p.width - 2.0 * r).abs() < 1e-9 && (p.side_x - g.finger[0]).abs() < 1e-9, "{p:?}");
    assert!(p.side_z <= band(r) * 1.01 && p.centre.norm() < 1e-7, "{p:?}");
    // A sphere of radius 0.04 m: a point.
    let ball = "shape = \"sphere\"\nradius = 0.04\nmass = 0.3\nposition = [0.68, 0.46, -0.16]";
    let sphere = Setup::new(
        Scene::from_file(&scene_with(
            dir.path(),
            ball,
            "count = 1\nfirst = [0.0, 0.0, 0.0]\nlast = [0.0, 0.0, 0.0]\nrpy = [3.141592653589793, 0.0, 1.5707963267948966]\npregrasp_height = 0.15",
        ))
        .unwrap(),
        None,
    )
    .unwrap();
    let p = sphere.pad_patch(&sphere.scene.grasps[0]).unwrap();
    assert!((p.width - 0.08).abs() < 1e-9 && p.side_x <= band(0.04) * 1.01 && p.side_z <= band(0.04) * 1.01, "{p:?}");
}

/// The grip model on a cylinder at rest against closed forms: the can standing,
/// grasped from above, carries its weight by friction alone, F = m g / (2 μ);
/// lying, grasped 0.02 m off its middle with tool x along its axis, its weight
/// also twists it about the closing axis, F = √((m g / 2)² + (m g d / (2 ρ))²) / μ
/// with ρ half the line contact's length (the finger's width, 0.042 m).
#[test]
fn the_grip_model_on_a_cylinder_is_the_closed_form() {
    let can = Setup::new(Scene::from_file(&common::repo("scenes/can.toml")).unwrap(), None).unwrap();
    let (m, mu, g) = (can.scene.object.mass, can.scene.gripper.friction.unwrap(), 9.81);
    assert!((can.chain.gravity.norm() - g).abs() < 1e-12);
    let still = postgrasp::metrics::ObjectMotion {
        acceleration: Vector3::zeros(),
        angular_velocity: Vector3::zeros(),
        angular_acceleration: Vector3::zeros(),
    };
    for grasp in &can.scene.grasps {
        let need = can.grip_model(grasp).unwrap().required(&can.scene.object.base_from_object, &still);
        let want = m * g / (2.0 * mu);
        assert!((need - want).abs() < 1e-9 * want, "{}: {need} vs {want}", grasp.label);
    }
    let d = 0.02;
    let lying = Rotation3::from_matrix_unchecked(Matrix3::new(0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0));
    let grasp = Grasp::new(1, "lying".into(), Pose::from_parts(Translation3::new(0.0, 0.0, d), lying), 0.15);
    // The can on its side: object z along base x, so the tool's z (object x) points down.
    let base_from_object =
        Pose::from_parts(Translation3::new(0.6, 0.3, -0.167), Rotation3::from_euler_angles(0.0, PI / 2.0, 0.0));
    let need = can.grip_model(&grasp).unwrap().required(&base_from_object, &still);
    let rho = can.scene.gripper.finger[0] / 2.0;
    let want = ((m * g / 2.0).powi(2) + (m * g * d / (2.0 * rho)).powi(2)).sqrt() / mu;
    assert!((need - want).abs() < 1e-4 * want, "{need} vs {want}");
}

/// A can stands on the table (its lowest rim on the top, its CoM above its
/// base), is evaluated and simulated with a welded grasp, and rests without
/// moving before it is grasped; a scene that lays it off its base or floats it
/// is refused; `pareto` compares its grasps by the grip objective.
#[test]
fn a_cylinder_stands_is_evaluated_and_simulated() {
    let dir = tempfile::tempdir().unwrap();
    let can = "shape = \"cylinder\"\nradius = 0.025\nlength = 0.12\ndensity = 800.0\nposition = [0.68, 0.46, -0.14]";
    let grasps = "count = 3\nfirst = [0.0, -0.01, 0.03]\nlast = [0.0, 0.01, 0.03]\n\
        rpy = [3.141592653589793, 0.0, 1.5707963267948966]\npregrasp_height = 0.15";
    let scene = scene_with(dir.path(), can, grasps);
    let s = Scene::from_file(&scene).unwrap();
    let expected = 800.0 * PI * 0.025f64.powi(2) * 0.12;
    assert!((s.object.mass - expected).abs() < 1e-12 * expected);
    let setup = Setup::new(s, None).unwrap();
    let task = &common::paper_tasks()[1];
    let run = evaluate_run(&setup, task, &setup.scene.grasps[1]).unwrap();
    assert!(run.metrics.is_some(), "{:?}", run.status);
    let sim =
        postgrasp::sim::simulate_run(&setup, task, &setup.scene.grasps[1], &postgrasp::sim::SimOptions::default())
            .unwrap();
    let start = sim.log[0].base_from_object.translation.vector;
    let before: f64 = sim
        .log
        .iter()
        .take_while(|l| !l.attached)
        .map(|l| (l.base_from_object.translation.vector - start).norm())
        .fold(0.0, f64::max);
    assert!(before < 1e-4, "the can moved {before:e} m before the grasp");
    assert!(sim.summary.status.label() == "ok", "{:?}", sim.summary.status);
    // Floating 1 cm above the table; lying on its side at a standing height;
    // tilted by 0.3 rad onto its rim, which touches the table at one point that its CoM is not above.
    let tilt: f64 = 0.3;
    let z = -0.20 + 0.06 * tilt.cos() + 0.025 * tilt.sin();
    let tilted = format!(
        "shape = \"cylinder\"\nradius = 0.025\nlength = 0.12\ndensity = 800.0\nposition = [0.68, 0.46, {z:?}]\nrpy = [{tilt:?}, 0.0, 0.0]"
    );
    for (object, says) in [
        (can.replace("-0.14", "-0.13"), "must stand on the table".to_string()),
        (format!("{can}\nrpy = [1.5707963267948966, 0.0, 0.0]"), "must stand on the table".to_string()),
        (tilted, format!("{:.6} m beside", (0.06 * tilt.sin() - 0.025 * tilt.cos()).abs())),
    ] {
        let bad = scene_with(dir.path(), &object, grasps);
        let e = Scene::from_file(&bad).err().unwrap().to_string();
        assert!(e.contains(&says), "{e}");
    }
    // The grip objective takes the cylinder (its line contacts) once the gripper gives a force and friction.
    let text = std::fs::read_to_string(&scene).unwrap();
    let gripping = dir.path().join("gripping.toml");
    std::fs::write(&gripping, text.replace("[gripper]", "[gripper]\nforce = 20.0\nfriction = 0.4")).unwrap();
    let out = dir.path().join("out");
    let o = common::bin()
        .args(["pareto", "--task", "tasks/task1.toml", "--objectives", "tov,grip", "--quiet", "--scene"])
        .arg(&gripping)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report/pareto_task1.json")).unwrap()).unwrap();
    assert!(report["feasible_count"].as_u64().unwrap() >= 1, "{report}");
}

/// The recordings draw the object as its shape: the shipped can as a
/// cylinder of its size, a mesh object as its triangles (each vertex once).
#[test]
fn recordings_show_the_object_s_shape() {
    use foxglove::Decode;
    let dir = tempfile::tempdir().unwrap();
    // Eight sides: the closing line (object x) joins two opposite vertices, so
    // fingers closing evenly about the grasp point meet both. On seven sides the
    // chord runs from a vertex to a face, off-centre, and the check `sweep` and
    // `simulate` make first finds a finger 1.5 mm inside: not simulated.
    let (p, t) = prism(8, 0.03, 0.1);
    write_obj(&dir.path().join("prism.obj"), &p, &t);
    let prism_scene = scene_with(
        dir.path(),
        "shape = \"mesh\"\nmesh = \"prism.obj\"\ndensity = 700.0\nposition = [0.68, 0.46, -0.15]",
        "count = 1\nfirst = [0.0, 0.0, 0.03]\nlast = [0.0, 0.0, 0.03]\n\
         rpy = [3.141592653589793, 0.0, 1.5707963267948966]\npregrasp_height = 0.15",
    );
    for (scene, name) in [(common::repo("scenes/can.toml"), "can"), (prism_scene, "prism")] {
        let out = dir.path().join(name);
        let o = common::bin()
            .args(["simulate", "--task", "tasks/task2.toml", "--grasp", "1", "--scene"])
            .arg(&scene)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let bytes = std::fs::read(out.join("task2_g01.mcap")).unwrap();
        common::validate_mcap(&bytes).unwrap();
        let mut seen = 0;
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            let m = m.unwrap();
            if m.channel.topic != "/scene" {
                continue;
            }
            let u = foxglove::messages::SceneUpdate::decode(&m.data[..]).unwrap();
            let object = u.entities.iter().find(|e| e.id == "object").expect("the object entity");
            assert!(object.cubes.is_empty(), "{name} drawn as a box");
            if name == "can" {
                let s = object.cylinders[0].size.as_ref().unwrap();
                assert_eq!((s.x, s.y, s.z), (0.066, 0.066, 0.122));
            } else {
                let tri = &object.triangles[0];
                assert_eq!(tri.points.len(), p.len());
                assert_eq!(tri.indices.len(), 3 * t.len());
            }
            seen += 1;
        }
        assert!(seen > 10, "{name}: {seen} scene updates");
    }
}

/// The dense set on the paper's box given as a 12-triangle mesh (antipodal
/// chords by ray casts) is the box's face grid: the same candidates, labels and
/// poses (to 1e-9 m), and the feasibility filter says the same of each.
#[test]
fn a_box_as_a_mesh_has_the_box_s_dense_candidates() {
    let dir = tempfile::tempdir().unwrap();
    let mesh_setup = paper_box_as_mesh(dir.path());
    let box_setup = common::paper_setup(None);
    let (a, b) = (mesh_setup.scene.dense_grasps(), box_setup.scene.dense_grasps());
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 50, "{} candidates", a.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.label, y.label);
        let d = (x.object_from_grasp.translation.vector - y.object_from_grasp.translation.vector).norm();
        assert!(d < 1e-9, "{}: {d:e} m apart", x.label);
        assert_eq!(x.object_from_grasp.rotation, y.object_from_grasp.rotation);
    }
    let task = &common::paper_tasks()[1];
    let ra = postgrasp::pipeline::comparison::evaluate_candidates(&mesh_setup, task, &a, &|| {}).unwrap();
    let rb = postgrasp::pipeline::comparison::evaluate_candidates(&box_setup, task, &b, &|| {}).unwrap();
    let label = |o: &postgrasp::pipeline::feasibility::CandidateOutcome| {
        o.rejection.as_ref().map_or("ok".to_string(), |r| r.label().to_string())
    };
    let (la, lb): (Vec<String>, Vec<String>) = (ra.iter().map(label).collect(), rb.iter().map(label).collect());
    assert_eq!(la, lb);
    assert!(la.iter().any(|l| l == "ok") && la.iter().any(|l| l == "gripper_width"), "{la:?}");
}

/// On the shipped can, `pareto --grasps dense` finds antipodal grasps: each
/// candidate's width between the pads is the cylinder's chord in closed form
/// (2 √(r² − d²) across, the length along the axis), some are feasible and on
/// a front, and grasps squeezing it against the table are rejected there.
#[test]
fn the_can_has_antipodal_grasps_that_pareto_compares() {
    let dir = tempfile::tempdir().unwrap();
    let o = common::bin()
        .args(["pareto", "--quiet", "--grasps", "dense", "--task", "tasks/task2.toml", "--scene", "scenes/can.toml"])
        .arg("--out")
        .arg(dir.path())
        .current_dir(common::repo("."))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("report/pareto_task2.json")).unwrap()).unwrap();
    let (radius, length) = (0.033, 0.122);
    let mut checked = 0;
    for c in r["candidates"].as_array().unwrap() {
        let p = common::vec3(&common::json_f64s(&c["position_in_object"]));
        let y = common::vec3(&common::json_f64s(&c["closing_axis_in_object"]));
        let Some(w) = c["closing_width"].as_f64() else { continue };
        let want = if y.z.abs() > 0.5 {
            length
        } else {
            // Distance of the closing line from the can's axis, in the horizontal plane.
            let across = Vector3::new(-y.y, y.x, 0.0);
            let d = Vector3::new(p.x, p.y, 0.0).dot(&across);
            2.0 * (radius * radius - d * d).sqrt()
        };
        assert!((w - want).abs() < 1e-9, "{}: width {w} against {want}", c["label"]);
        checked += 1;
    }
    assert!(checked > 20, "{checked} widths");
    assert!(r["feasible_count"].as_u64().unwrap() > 0, "no feasible grasp: {}", r["rejected_by"]);
    assert!(!r["front"].as_array().unwrap().is_empty());
    assert!(r["rejected_by"]["table_collision"].as_u64().unwrap_or(0) > 0, "{}", r["rejected_by"]);
}

/// The shipped mug (concave, with a handle) and bottle (long), as
/// tools/gen_objects.py writes them: their meshes pass the checks, the mug's
/// CoM sits towards its handle and its volume is the cup's and the bars' in
/// closed form; the dense set holds feasible grasps across each, and one of
/// them simulated settles within half a millimetre, stands still until the
/// grasp and ends ok.
#[test]
fn the_shipped_mug_and_bottle_are_grasped_and_simulated() {
    let task = &common::paper_tasks()[1];
    for name in ["mug", "bottle"] {
        let setup = Setup::new(Scene::from_file(&common::repo(&format!("scenes/{name}.toml"))).unwrap(), None).unwrap();
        let o = &setup.scene.object;
        let Solid::Mesh(mesh) = &o.solid else { panic!("{name} is a mesh") };
        if name == "mug" {
            // A 32-gon cup (circumradius 40 mm outside, 35 mm inside, 95 mm tall, 8 mm base) and three bars.
            let polygon = |r: f64| 16.0 * r * r * (2.0 * PI / 32.0).sin();
            let cup = polygon(0.040) * 0.095 - polygon(0.035) * (0.095 - 0.008);
            let face = 0.040 * (PI / 32.0).cos();
            let bars = 2.0 * (0.030 - 1e-4) * 0.006 * 0.010 + 0.008 * 0.006 * 0.055;
            assert!((mesh.volume() - cup - bars).abs() < 1e-9 * (cup + bars), "{} vs {}", mesh.volume(), cup + bars);
            assert!(o.com.x > 1e-3 && o.com.x < face, "the mug's CoM {:?}", o.com);
        }
        let grasps = setup.scene.dense_grasps();
        let outcomes = postgrasp::pipeline::comparison::evaluate_candidates(&setup, task, &grasps, &|| {}).unwrap();
        let feasible: Vec<usize> = (0..grasps.len()).filter(|&i| outcomes[i].rejection.is_none()).collect();
        assert!(feasible.len() >= 4, "{name}: {} feasible of {}", feasible.len(), grasps.len());
        let g = &grasps[feasible[feasible.len() / 2]];
        let sim = postgrasp::sim::simulate_run(&setup, task, g, &postgrasp::sim::SimOptions::default()).unwrap();
        // The triangle mesh settles on the table in its first half second
        // (the mug by 0.32 mm, its CoM off its axis), then stands still.
        let at = |t: f64| sim.log.iter().find(|l| l.t >= t).unwrap().base_from_object.translation.vector;
        let (start, settled) = (at(0.0), at(0.5));
        let before: Vec<&postgrasp::sim::StepLog> = sim.log.iter().take_while(|l| !l.attached).collect();
        let settle = (settled - start).norm();
        let after =
            before.iter().filter(|l| l.t >= 0.5).map(|l| (l.base_from_object.translation.vector - settled).norm());
        let after = after.fold(0.0, f64::max);
        assert!(settle < 5e-4, "{name} settled by {settle:e} m");
        assert!(after < 1e-5, "{name} moved {after:e} m after settling, before the grasp");
        assert_eq!(sim.summary.status.label(), "ok", "{name} {}: {:?}", g.label, sim.summary.status);
    }
}

/// An STL file (ASCII, a triangle soup: every corner written once per
/// triangle) reads as the same solid as the OBJ: vertices merged, volume and
/// inertia equal, `scale` applied (a file in millimetres).
#[test]
fn an_stl_file_is_the_same_solid_as_the_obj() {
    let dir = tempfile::tempdir().unwrap();
    let (p, t) = prism(7, 30.0, 110.0);
    let mut stl = String::from("solid prism\n");
    for f in &t {
        stl.push_str("facet normal 0 0 0\nouter loop\n");
        for &i in f {
            stl.push_str(&format!("vertex {:?} {:?} {:?}\n", p[i][0], p[i][1], p[i][2]));
        }
        stl.push_str("endloop\nendfacet\n");
    }
    stl.push_str("endsolid prism\n");
    std::fs::write(dir.path().join("prism.stl"), stl).unwrap();
    let from_stl = TriMesh::from_file(&dir.path().join("prism.stl"), 1e-3, 1000).unwrap();
    assert_eq!(from_stl.vertices.len(), p.len(), "corners merged");
    let metres: Vec<[f64; 3]> = p.iter().map(|v| v.map(|x| x * 1e-3)).collect();
    let (a, b) = (volume_properties(&Solid::Mesh(from_stl)), volume_properties(&Solid::Mesh(mesh(&metres, &t))));
    // STL stores single precision: 6e-8 relative.
    assert!((a.volume - b.volume).abs() < 1e-6 * b.volume, "{} vs {}", a.volume, b.volume);
    assert!(rel(&a.inertia_com(1.0), &b.inertia_com(1.0)) < 1e-6);
}
