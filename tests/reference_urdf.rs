//! postgrasp's urdf/baxter.urdf reproduces Rethink's reference model: FK, M, τ
//! and J of both arms equal on random states to 1e-12.

mod common;

use common::*;
use postgrasp::dynamics::{crba, rnea};
use postgrasp::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use postgrasp::Data;
use proptest::prelude::*;

const TOL: f64 = 1e-12;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn project_urdf_equals_reference((q, v, a) in baxter_state()) {
        let (ours, reference) = (project_tree(), reference_tree());
        for side in ["left", "right"] {
            let (c1, c2) = (arm_chain(&ours, side), arm_chain(&reference, side));
            prop_assert_eq!(c1.joint_names(), c2.joint_names());
            let (mut d1, mut d2) = (Data::new(&c1), Data::new(&c2));
            let x1 = forward_kinematics(&c1, &mut d1, &q).to_vec();
            let x2 = forward_kinematics(&c2, &mut d2, &q).to_vec();
            for (i, (a1, a2)) in x1.iter().zip(&x2).enumerate() {
                let e = (a1.to_homogeneous() - a2.to_homogeneous()).amax();
                prop_assert!(e <= TOL, "{side} body {i}: pose differs by {e:e}");
            }
            // Same frames under both naming schemes.
            for (f1, f2) in [(format!("{side}_gripper"), format!("{side}_gripper")), (format!("{side}_hand"), format!("{side}_hand_link")), (format!("{side}_gripper_base"), format!("{side}_gripper_base_link"))] {
                let p1 = frame_placement(&c1, &mut d1, &q, c1.frame_id(&f1).unwrap());
                let p2 = frame_placement(&c2, &mut d2, &q, c2.frame_id(&f2).unwrap());
                prop_assert!((p1.to_homogeneous() - p2.to_homogeneous()).amax() <= TOL, "{f1} vs {f2}");
            }
            let e = (crba(&c1, &mut d1, &q) - crba(&c2, &mut d2, &q)).amax();
            prop_assert!(e <= TOL, "{side}: M differs by {e:e}");
            let e = (rnea(&c1, &mut d1, &q, &v, &a) - rnea(&c2, &mut d2, &q, &v, &a)).amax();
            prop_assert!(e <= TOL * 10.0, "{side}: tau differs by {e:e}");
            let (t1, t2) = (c1.frame_id(&format!("{side}_gripper")).unwrap(), c2.frame_id(&format!("{side}_gripper")).unwrap());
            let j1 = frame_jacobian(&c1, &mut d1, &q, t1, ReferenceFrame::LocalWorldAligned).clone();
            let j2 = frame_jacobian(&c2, &mut d2, &q, t2, ReferenceFrame::LocalWorldAligned).clone();
            prop_assert!((j1 - j2).amax() <= TOL, "{side}: J differs");
        }
    }
}

/// Limits and damping carried over: the chain's joints match the reference's.
#[test]
fn limits_and_damping_match_reference() {
    for side in ["left", "right"] {
        let (c1, c2) = (arm_chain(&project_tree(), side), arm_chain(&reference_tree(), side));
        for (b1, b2) in c1.bodies.iter().zip(&c2.bodies) {
            assert_eq!(b1.limit, b2.limit, "{}", b1.joint_name);
            assert_eq!(b1.damping, b2.damping, "{}", b1.joint_name);
            assert!((b1.inertia.mass - b2.inertia.mass).abs() < 1e-12, "{}", b1.joint_name);
        }
        assert_eq!(c1.nv(), 7);
    }
}
