//! The grip model's required squeeze (`metrics/grip.rs`) against an
//! independent formulation: the two pads' contact forces solved from the grasp
//! matrix (pad positions and normals, nothing of the module's closed-form
//! split), the squeeze found by bisection over the friction constraints.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use postgrasp::metrics::{required_squeeze, required_wrench};
use postgrasp::metrics::{GripProblem, ObjectMotion, PadContact};
use postgrasp::spatial::Pose;

/// The pads' forces for mean normal force `squeeze` and torsion transfer `s`:
/// `[N_a, t_ax, t_az, τ_a, N_b, t_bx, t_bz, τ_b]`, pad a at `+w/2` along y
/// pushing along −y, pad b at `−w/2` pushing along +y, each with a tangential
/// force in its x-z plane and a torsion about y, solved from the wrench
/// balance `G λ = [f; n]` about the patches' midpoint plus the two rows that
/// fix the squeeze and the torsion split (the grasp matrix's null space).
fn pad_forces(w: f64, f: &Vector3<f64>, n: &Vector3<f64>, squeeze: f64, s: f64) -> SVector<f64, 8> {
    let mut g = SMatrix::<f64, 8, 8>::zeros();
    let mut rhs = SVector::<f64, 8>::zeros();
    // Each pad's wrench on the object: force F_i at r_i, plus torsion about y.
    for (pad, (side, push)) in [(0usize, (1.0, -1.0)), (4, (-1.0, 1.0))] {
        let r = Vector3::new(0.0, side * w / 2.0, 0.0);
        // Columns: the wrench of a unit of each of the pad's four unknowns.
        let units = [Vector3::new(0.0, push, 0.0), Vector3::x(), Vector3::z()];
        for (k, u) in units.iter().enumerate() {
            let m = r.cross(u);
            for row in 0..3 {
                g[(row, pad + k)] = u[row];
                g[(row + 3, pad + k)] = m[row];
            }
        }
        g[(4, pad + 3)] = 1.0; // torsion about y
    }
    rhs.fixed_rows_mut::<3>(0).copy_from(f);
    rhs.fixed_rows_mut::<3>(3).copy_from(n);
    // Row 6: the squeeze is the pads' mean normal force; row 7: the torsion split.
    g[(6, 0)] = 0.5;
    g[(6, 4)] = 0.5;
    rhs[6] = squeeze;
    g[(7, 3)] = 0.5;
    g[(7, 7)] = -0.5;
    rhs[7] = s;
    g.lu().solve(&rhs).expect("the pads' forces are determined")
}

/// Whether both pads stay inside their limit surfaces.
fn holds(c: &PadContact, f: &Vector3<f64>, n: &Vector3<f64>, squeeze: f64, s: f64) -> bool {
    let l = pad_forces(c.width, f, n, squeeze, s);
    [0usize, 4].iter().all(|&p| {
        let (normal, tx, tz, tau) = (l[p], l[p + 1], l[p + 2], l[p + 3]);
        normal >= 0.0
            && (tx * tx + tz * tz + (tau / c.torsion_radius).powi(2)).sqrt() <= c.friction * normal * (1.0 + 1e-12)
    })
}

/// The smallest squeeze with the torsion shared equally (the module's
/// assumption), by bisection to 1e-10 N.
fn bisected_squeeze(c: &PadContact, f: &Vector3<f64>, n: &Vector3<f64>) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut guard = 0;
    while !holds(c, f, n, hi, 0.0) {
        hi *= 2.0;
        guard += 1;
        assert!(guard < 60, "no squeeze holds {f:?} {n:?}");
    }
    if holds(c, f, n, 0.0, 0.0) {
        return 0.0;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if holds(c, f, n, mid, 0.0) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

fn contact() -> PadContact {
    PadContact { friction: 0.5, torsion_radius: 0.02, width: 0.15, centre: Vector3::new(0.0, 0.0, 0.02) }
}

/// Loads along the closing axis (a lateral acceleration, gravity tilted along
/// the grasp's y) put more normal force on one pad than on the other: the
/// closed form equals the grasp-matrix solution. Weighting the closing-axis
/// load by anything but one half (1/2.2, say) misses by 0.4 N or more here.
#[test]
fn the_squeeze_under_a_load_along_the_closing_axis_equals_the_grasp_matrix_solution() {
    let c = contact();
    let cases = [
        (Vector3::new(0.0, 10.0, 3.9), Vector3::zeros()),
        (Vector3::new(0.0, -10.0, 3.9), Vector3::zeros()),
        (Vector3::new(1.5, 9.0, 3.9), Vector3::new(0.05, 0.0, -0.08)),
        (Vector3::new(-2.0, 12.0, -1.0), Vector3::new(-0.1, 0.03, 0.2)),
        (Vector3::new(0.3, -8.0, 2.0), Vector3::new(0.02, -0.04, 0.01)),
    ];
    for (f, n) in cases {
        let closed = required_squeeze(&c, &f, &n);
        let solved = bisected_squeeze(&c, &f, &n);
        assert!((closed - solved).abs() < 1e-8, "f {f:?} n {n:?}: closed form {closed} N, grasp matrix {solved} N");
        assert!(f.y.abs() * (0.5 - 1.0 / 2.2) > 0.35, "the case loads the closing axis");
    }
}

/// Through the whole model: the object accelerating sideways along the
/// closing axis at 3 m/s² (the wrench from `required_wrench`, the squeeze from
/// the grasp matrix), and the same with gravity tilted 30° towards the grasp's y.
#[test]
fn the_grip_model_under_a_lateral_acceleration_equals_the_grasp_matrix_solution() {
    let mass = 0.4;
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.0021, 0.0096, 0.0091));
    let c = contact();
    for (acc, gravity) in [
        (Vector3::new(0.0, 3.0, 0.0), Vector3::new(0.0, 0.0, -9.81)),
        (Vector3::new(0.0, 0.0, 0.5), Vector3::new(0.0, 9.81 * 0.5, -9.81 * 0.75f64.sqrt())),
    ] {
        let model = GripProblem {
            contact: c,
            mass,
            inertia_com: inertia,
            object_from_grasp: Pose::translation(0.03, 0.0, 0.1),
            gravity,
            available: 20.0,
        };
        let motion = ObjectMotion {
            acceleration: acc,
            angular_velocity: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
        };
        let base_from_object = Pose::identity();
        let got = model.required(&base_from_object, &motion);
        let grasp = base_from_object * model.object_from_grasp;
        let (f, n) = required_wrench(mass, &inertia, &gravity, &motion, &base_from_object, &grasp, &c.centre);
        assert!(f.y.abs() > 1.0, "the load has a closing-axis part: {f:?}");
        let solved = bisected_squeeze(&c, &f, &n);
        assert!((got - solved).abs() < 1e-8, "grip model {got} N vs grasp matrix {solved} N");
    }
}

/// The torsion radii against their closed forms: rapier's four-corner contact
/// on an `a x b` patch resists torsion at the corners, half a diagonal from
/// the centre (a 3-4-5 rectangle: 2.5); the uniform-pressure patch at the mean
/// distance of its points from the centre, `I(a/2, b/2) / (ab/4)` with
/// `I(p, q) = ∫₀^p ∫₀^q √(x² + y²) dy dx
///          = (2pq·d + p³ ln((q + d)/p) + q³ ln((p + d)/q)) / 6`, d = √(p² + q²)
/// (for a unit square (√2 + ln(1 + √2))/6 = 0.3826).
#[test]
fn torsion_radii_equal_their_closed_forms() {
    use postgrasp::metrics::{corner_radius, uniform_patch_radius};
    assert!((corner_radius(3.0, 4.0) - 2.5).abs() < 1e-15);
    assert!((corner_radius(0.03, 0.04) - 0.025).abs() < 1e-15);
    let mean = |a: f64, b: f64| {
        let (p, q) = (a / 2.0, b / 2.0);
        let d = p.hypot(q);
        (2.0 * p * q * d + p.powi(3) * ((q + d) / p).ln() + q.powi(3) * ((p + d) / q).ln()) / 6.0 / (p * q)
    };
    assert!((mean(1.0, 1.0) - (2f64.sqrt() + (1.0 + 2f64.sqrt()).ln()) / 6.0).abs() < 1e-15);
    for (a, b) in [(1.0, 1.0), (0.02, 0.035), (0.05, 0.01), (3.0, 0.2)] {
        let (got, want) = (uniform_patch_radius(a, b), mean(a, b));
        assert!((got / want - 1.0).abs() < 1e-5, "{a} x {b}: {got} against {want}");
    }
}

/// The wrench of a spinning, tilted object against Newton's second law summed
/// over point masses: eight masses at the corners of a box (its inertia is
/// theirs, `Σ mᵢ (|rᵢ|² 1 − rᵢ rᵢᵀ)`), each accelerating as a point of the rigid
/// body, `aᵢ = a + α × rᵢ + ω × (ω × rᵢ)`; the force and moment about the
/// patches' midpoint are `Σ mᵢ (aᵢ − g)` and `Σ (pᵢ − c) × mᵢ (aᵢ − g)`. No
/// `I α + ω × I ω`, no `R I Rᵀ`, no moment transfer: a wrong gyroscopic term,
/// a wrong rotation of the inertia or a wrong sign in the transfer misses here.
#[test]
fn the_wrench_on_a_spinning_tilted_object_equals_the_sum_over_its_point_masses() {
    use nalgebra::{Point3, Rotation3};
    let half = Vector3::new(0.25, 0.075, 0.1);
    let m_i = 0.05;
    let corners: Vec<Vector3<f64>> = (0..8)
        .map(|k| {
            let s = |b: usize| if k & b == 0 { -1.0 } else { 1.0 };
            Vector3::new(s(1) * half.x, s(2) * half.y, s(4) * half.z)
        })
        .collect();
    let inertia_body = corners
        .iter()
        .fold(Matrix3::zeros(), |acc, r| acc + (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * m_i);
    let mass = m_i * corners.len() as f64;
    let gravity = Vector3::new(0.0, 0.0, -9.81);
    let rotation = Rotation3::from_euler_angles(0.4, -0.7, 1.1);
    let base_from_object = Pose::from_parts(nalgebra::Translation3::new(0.6, 0.2, 0.3), rotation);
    let object_from_grasp = Pose::from_parts(
        nalgebra::Translation3::new(0.1, 0.0, 0.1),
        Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.3),
    );
    let c = contact();
    let model =
        GripProblem { contact: c, mass, inertia_com: inertia_body, object_from_grasp, gravity, available: 20.0 };
    let motion = ObjectMotion {
        acceleration: Vector3::new(0.8, -0.5, 1.2),
        angular_velocity: Vector3::new(1.5, -2.0, 2.5),
        angular_acceleration: Vector3::new(-3.0, 4.0, 2.0),
    };
    let base_from_grasp = base_from_object * object_from_grasp;
    let centre = base_from_grasp * Point3::from(c.centre);
    let (mut f_sum, mut n_sum) = (Vector3::zeros(), Vector3::zeros());
    for body in &corners {
        let r = rotation * body;
        let (w, al) = (motion.angular_velocity, motion.angular_acceleration);
        let a = motion.acceleration + al.cross(&r) + w.cross(&w.cross(&r));
        let force = (a - gravity) * m_i;
        let p = base_from_object.translation.vector + r;
        f_sum += force;
        n_sum += (p - centre.coords).cross(&force);
    }
    let to_grasp = base_from_grasp.rotation.inverse();
    let (f_want, n_want) = (to_grasp * f_sum, to_grasp * n_sum);
    let inertia_base = rotation.matrix() * inertia_body * rotation.matrix().transpose();
    let (f, n) =
        required_wrench(mass, &inertia_base, &gravity, &motion, &base_from_object, &base_from_grasp, &c.centre);
    assert!((f - f_want).norm() < 1e-12 * f_want.norm(), "force {f:?} vs point masses {f_want:?}");
    assert!((n - n_want).norm() < 1e-12 * n_want.norm(), "moment {n:?} vs point masses {n_want:?}");
    // The gyroscopic term and the transfer both matter in this case.
    let gyro = motion.angular_velocity.cross(&(inertia_base * motion.angular_velocity));
    assert!(gyro.norm() > 0.05 * n_want.norm(), "ω × Iω is {gyro:?} of {n_want:?}");
    // Through the model: the squeeze from the inertia in object axes, rotated by the model.
    let got = model.required(&base_from_object, &motion);
    let want = required_squeeze(&c, &f_want, &n_want);
    assert!((got - want).abs() < 1e-9 * want, "grip model {got} N vs point masses {want} N");
}
