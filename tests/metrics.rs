//! The pointwise metrics against independent computations and closed forms.

mod common;

use common::*;
use nalgebra::{DMatrix, Matrix3, Matrix6, Matrix6xX, Translation3, Vector3, Vector6};
use postgrasp::dynamics::op_space_inertia_inverse;
use postgrasp::kinematics::{frame_jacobian, ReferenceFrame};
use postgrasp::metrics::tov_a2_svd;
use postgrasp::metrics::{effective_mass, tov_a2};
use postgrasp::model::Payload;
use postgrasp::spatial::Pose;
use postgrasp::Data;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// a² by Cholesky equals a² by SVD and by an explicit inverse of JJᵀ.
    #[test]
    fn tov_a2_agrees_with_svd_and_inverse((q, _v, _a) in baxter_state(), u in prop::array::uniform6(-1.0..1.0f64)) {
        let u = Vector6::from(u);
        prop_assume!(u.norm() > 1e-3);
        let chain = arm_chain(&project_tree(), "left");
        let mut d = Data::new(&chain);
        let frame = chain.frame_id("left_gripper").unwrap();
        let j = frame_jacobian(&chain, &mut d, &q, frame, ReferenceFrame::LocalWorldAligned).clone();
        let a2 = tov_a2(&j, &u);
        let un = u.normalize();
        let jjt = &j * j.transpose();
        let explicit = 1.0 / un.dot(&(jjt.try_inverse().unwrap() * un));
        prop_assert!((a2 - tov_a2_svd(&j, &u)).abs() <= 1e-9 * a2, "svd: {a2:e} vs {:e}", tov_a2_svd(&j, &u));
        // The explicit inverse of JJᵀ is itself only accurate to ~κ(JJᵀ)·ε (near the wrist
        // singularity κ reaches 1e8): the comparison allows for the reference's own error.
        let sv = jjt.symmetric_eigenvalues();
        let kappa = sv.max() / sv.min();
        prop_assert!((a2 - explicit).abs() <= (1e-9 + 1e-15 * kappa) * a2, "explicit: {a2:e} vs {explicit:e}, κ(JJᵀ) = {kappa:e}");
        // Basis invariance: LOCAL Jacobian with u rotated into the frame gives the same a².
        let jl = frame_jacobian(&chain, &mut d, &q, frame, ReferenceFrame::Local).clone();
        let r = postgrasp::kinematics::frame_placement(&chain, &mut d, &q, frame).rotation;
        let ul = Vector6::from_iterator((r.inverse() * un.fixed_rows::<3>(0)).iter().chain((r.inverse() * un.fixed_rows::<3>(3)).iter()).copied());
        prop_assert!((tov_a2(&jl, &ul) - a2).abs() <= 1e-9 * a2, "basis");
        // m_e from the Cholesky Λ⁻¹ equals 1/(uᵀ J M⁻¹ Jᵀ u) with an explicit M⁻¹.
        let li = op_space_inertia_inverse(&chain, &mut d, &q, frame);
        let m = postgrasp::dynamics::crba(&chain, &mut d, &q).clone();
        let me_explicit = 1.0 / un.dot(&(&j * m.try_inverse().unwrap() * j.transpose() * un));
        let me = effective_mass(&li, &u);
        prop_assert!((me - me_explicit).abs() <= 1e-9 * me);
    }

    /// A point mass m at the tool adds m to the translational block of Λ:
    /// Λ(arm + m) = Λ(arm) + m·diag(I₃, 0) (Woodbury; exact for redundant arms too).
    #[test]
    fn point_payload_adds_to_translational_lambda((q, _v, _a) in baxter_state(), m in 0.05..5.0f64) {
        let bare = arm_chain(&project_tree(), "left");
        let p = Payload { frame: "left_gripper".into(), frame_from_com: Pose::from_parts(Translation3::identity(), nalgebra::Rotation3::identity()), mass: m, inertia_com: Matrix3::zeros() };
        let loaded = bare.with_payload(&p).unwrap();
        let frame = bare.frame_id("left_gripper").unwrap();
        let li_bare = op_space_inertia_inverse(&bare, &mut Data::new(&bare), &q, frame);
        let li_loaded = op_space_inertia_inverse(&loaded, &mut Data::new(&loaded), &q, frame);
        let mut add = Matrix6::zeros();
        add.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * m));
        let want = (li_bare.try_inverse().unwrap() + add).try_inverse().unwrap();
        let e = (li_loaded - want).amax();
        prop_assert!(e <= 1e-9 * li_loaded.amax(), "Λ⁻¹ differs by {e:e}");
        // Along a pure translation d, the closed form of the effective mass.
        let dir = Vector6::new(0.3, -0.5, 0.8, 0.0, 0.0, 0.0);
        let closed = 1.0 / dir.normalize().dot(&(want * dir.normalize()));
        prop_assert!((effective_mass(&li_loaded, &dir) - closed).abs() <= 1e-9 * closed);
    }
}

/// At and near a singularity a² is finite, non-negative and tends to 0, never NaN.
#[test]
fn tov_a2_at_singularities() {
    // A Jacobian that cannot move along x at all (row 0 zero), and one that almost cannot.
    let base = DMatrix::from_fn(6, 7, |r, c| ((r * 7 + c) as f64 * 0.37).sin());
    for scale in [0.0, 1e-9, 1e-15] {
        let mut j = Matrix6xX::from_column_slice(base.as_slice());
        for c in 0..7 {
            j[(0, c)] *= scale;
        }
        let along_x = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let a2 = tov_a2(&j, &along_x);
        assert!(a2.is_finite() && a2 >= 0.0, "scale {scale}: a² = {a2}");
        assert!(a2 <= scale * scale * 10.0, "scale {scale}: a² = {a2} should vanish like the scale²");
        // Orthogonal to the lost direction the radius stays positive (scale 0: exactly rank 5).
        let along_y = Vector6::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        assert!(tov_a2(&j, &along_y).is_finite());
        let svd = tov_a2_svd(&j, &along_x);
        assert!(svd.is_finite() && svd >= 0.0);
    }
    // A 3-joint Jacobian spans only 3 of 6 directions.
    let j3 = Matrix6xX::from_column_slice(&[
        1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
    ]);
    assert_eq!(tov_a2(&j3, &Vector6::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)), 0.0);
    // Half in its range, half out (x and ωx): no joint speed moves the tool along it, so 0,
    // not the 2 that the part in the range alone would give (docs/checks.md).
    assert_eq!(tov_a2(&j3, &Vector6::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0)), 0.0);
    assert!((tov_a2(&j3, &Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0)) - 1.0).abs() < 1e-12);
    assert_eq!(tov_a2(&j3, &Vector6::zeros()), 0.0);
    // Effective mass: infinite along a direction the arm cannot yield in, never NaN.
    let li = Matrix6::from_diagonal(&Vector6::new(0.0, 1.0, 1.0, 1.0, 1.0, 1.0));
    assert_eq!(effective_mass(&li, &Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0)), f64::INFINITY);
    assert!((effective_mass(&li, &Vector6::new(0.0, 2.0, 0.0, 0.0, 0.0, 0.0)) - 1.0).abs() < 1e-15);
}

/// The uniform box inertia used for the paper's object, by hand: 0.4 kg, 0.15 x 0.5 x 0.2 m.
#[test]
fn uniform_box_inertia_closed_form() {
    let i = postgrasp::spatial::SpatialInertia::uniform_box(0.4, Vector3::new(0.15, 0.5, 0.2)).inertia_com();
    let want = [0.4 / 12.0 * (0.25 + 0.04), 0.4 / 12.0 * (0.0225 + 0.04), 0.4 / 12.0 * (0.0225 + 0.25)];
    for k in 0..3 {
        assert!((i[(k, k)] - want[k]).abs() < 1e-15);
    }
}

/// The documented edge cases of a²: 0 for `u = 0` and for a non-finite `u`;
/// exactly 0 along a direction outside the range of a rank-5 Jacobian (its
/// sixth singular value is rounding error: 0 at J x 1e-3 and x 1e3, 5e-17
/// σ_max at x 1 and 2e-17 σ_max at x 1e6) at any scale of J, from
/// QR (which falls back to the SVD) and from the SVD alone; and a full-rank J
/// (x 1e3 and x 1e-3) against the explicit inverse, a² scaling with the square.
#[test]
fn a2_edge_cases_hold_at_any_scale() {
    let q = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1);
    let mut rot = Matrix6::zeros();
    rot.fixed_view_mut::<3, 3>(0, 0).copy_from(q.matrix());
    rot.fixed_view_mut::<3, 3>(3, 3).copy_from(&(nalgebra::Rotation3::from_euler_angles(-0.4, 0.2, 0.9)).into_inner());
    // Rank 5: the sixth row of the unrotated J is zero, so the rotated sixth axis is out of reach.
    let base = Matrix6xX::from_fn(7, |i, j| {
        if i == 5 {
            0.0
        } else {
            ((i * 7 + j) as f64 * 0.37).sin() + 0.1 * f64::from(u8::from(i == j))
        }
    });
    let missing = rot * Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    for scale in [1e-3, 1.0, 1e3, 1e6] {
        let jac = rot * &base * scale;
        assert_eq!(tov_a2(&jac, &missing), 0.0, "scale {scale}: QR path");
        assert_eq!(tov_a2_svd(&jac, &missing), 0.0, "scale {scale}: SVD");
        assert_eq!(tov_a2(&jac, &Vector6::zeros()), 0.0);
        assert_eq!(tov_a2(&jac, &Vector6::repeat(f64::INFINITY)), 0.0);
        assert_eq!(tov_a2(&jac, &Vector6::repeat(f64::NAN)), 0.0);
        // The effective mass's documented 0 for u = 0 (and a non-finite u), not ∞ or NaN.
        let lambda_inv = &jac * jac.transpose();
        for u in [Vector6::zeros(), Vector6::repeat(f64::INFINITY), Vector6::repeat(f64::NAN)] {
            assert_eq!(effective_mass(&lambda_inv, &u), 0.0, "{u:?}");
        }
    }
    let full = Matrix6xX::from_fn(7, |i, j| ((i * 7 + j) as f64 * 0.37).sin() + 2.0 * f64::from(u8::from(i == j)));
    let u = Vector6::new(0.3, -0.2, 0.5, 0.1, 0.7, -0.4).normalize();
    for scale in [1e-3, 1.0, 1e3] {
        let jac = &full * scale;
        let inv = (&jac * jac.transpose()).try_inverse().unwrap();
        let want = 1.0 / (u.transpose() * inv * u)[0];
        let got = tov_a2(&jac, &u);
        assert!((got / want - 1.0).abs() < 1e-10, "scale {scale}: {got} against {want}");
        assert!((got / (scale * scale) / tov_a2(&full, &u) - 1.0).abs() < 1e-10);
    }
}

/// A Jacobian whose rows are nearly the coordinate axes (each Householder step
/// of the QR meets a column already almost reduced, where the reflection's
/// sign must avoid cancellation): a² by QR equals `1 / (uᵀ (J Jᵀ)⁻¹ u)` with
/// an explicit inverse (κ(J Jᵀ) ≈ 2 here, so the inverse is exact to ~1e-15)
/// to 1e-12. (nalgebra's SVD is 1.2e-10 off at δ = 1e-9 on this J: the QR,
/// not the SVD, is the accurate path.)
#[test]
fn a2_of_a_nearly_axis_aligned_jacobian() {
    for delta in [1e-5, 1e-9, 1e-13] {
        let jac = Matrix6xX::from_fn(7, |i, j| {
            f64::from(u8::from(i == j)) * (1.0 + 0.1 * i as f64) + delta * ((i * 7 + j) as f64 * 0.91).cos()
        });
        let inv = (&jac * jac.transpose()).try_inverse().unwrap();
        for u in [Vector6::new(1.0, 1.0, 1.0, 1.0, 1.0, 1.0), Vector6::new(0.2, -0.5, 0.1, 0.9, -0.3, 0.4)] {
            let n = u.normalize();
            let want = 1.0 / (n.transpose() * inv * n)[0];
            let got = tov_a2(&jac, &u);
            assert!((got / want - 1.0).abs() < 1e-12, "delta {delta}: QR {got} against {want}");
        }
    }
}
