//! The analytic core against Pinocchio 4.1 (tools/pinocchio_golden.py), on
//! Rethink's reference URDF and on postgrasp's own, both arms, with and without
//! a payload, gravity on and off. Tolerance 1e-9 relative (max(1, |ref|)).

mod common;

use common::*;
use nalgebra::{Matrix3, Translation3, Vector3, Vector6};
use postgrasp::dynamics::{crba, gravity_torques, nonlinear_effects, op_space_inertia_inverse, rnea};
use postgrasp::kinematics::{frame_jacobian, frame_placement, ReferenceFrame};
use postgrasp::metrics::{effective_mass, tov_a2};
use postgrasp::model::{Chain, Payload, RobotTree};
use postgrasp::spatial::{rotation_from_rpy, Pose};
use postgrasp::Data;
use serde_json::Value;

const TOL: f64 = 1e-9;

fn check_tree(tree: &RobotTree, label: &str) {
    let fixture: Value =
        serde_json::from_str(&std::fs::read_to_string(repo("tests/fixtures/pinocchio_baxter.json")).unwrap()).unwrap();
    let p = &fixture["payload"];
    let size = json_f64s(&p["size"]);
    let (xyz, rpy) = (json_f64s(&p["xyz"]), json_f64s(&p["rpy"]));
    let mut checked = 0;
    for side in ["left", "right"] {
        let arm = &fixture["arms"][side];
        let bare = arm_chain(tree, side);
        assert_eq!(bare.joint_names(), f_names(&arm["joints"]));
        let frame_name = arm["frame"].as_str().unwrap();
        let frame_from_com =
            Pose::from_parts(Translation3::from(vec3(&xyz)), rotation_from_rpy([rpy[0], rpy[1], rpy[2]]));
        let loaded = bare
            .with_payload(&Payload::uniform_box(frame_name, frame_from_com, p["mass"].as_f64().unwrap(), vec3(&size)))
            .unwrap();
        for c in arm["cases"].as_array().unwrap() {
            let chain: Chain = if c["payload"].as_bool().unwrap() { loaded.clone() } else { bare.clone() };
            let chain = if c["gravity"].as_bool().unwrap() { chain } else { chain.with_gravity(Vector3::zeros()) };
            let frame = chain.frame_id(frame_name).unwrap();
            let (q, v, a, u) = (json_f64s(&c["q"]), json_f64s(&c["v"]), json_f64s(&c["a"]), json_f64s(&c["u"]));
            let mut d = Data::new(&chain);
            let ctx = format!("{label} {side} payload={} gravity={}", c["payload"], c["gravity"]);
            let e = rel_err(rnea(&chain, &mut d, &q, &v, &a).as_slice(), &json_f64s(&c["tau"]));
            assert!(e <= TOL, "{ctx}: rnea differs by {e:e}");
            let e = rel_err(nonlinear_effects(&chain, &mut d, &q, &v).as_slice(), &json_f64s(&c["nle"]));
            assert!(e <= TOL, "{ctx}: nle differs by {e:e}");
            let e = rel_err(gravity_torques(&chain, &mut d, &q).as_slice(), &json_f64s(&c["g"]));
            assert!(e <= TOL, "{ctx}: g differs by {e:e}");
            // nalgebra is column-major, the fixture row-major: compare transposes.
            let m = crba(&chain, &mut d, &q).transpose();
            let e = rel_err(m.as_slice(), &json_f64s(&c["M"]));
            assert!(e <= TOL, "{ctx}: M differs by {e:e}");
            let pose = frame_placement(&chain, &mut d, &q, frame);
            assert!(rel_err(pose.translation.vector.as_slice(), &json_f64s(&c["position"])) <= TOL, "{ctx}: position");
            let rot: Matrix3<f64> = *pose.rotation.matrix();
            assert!(rel_err(rot.transpose().as_slice(), &json_f64s(&c["rotation"])) <= TOL, "{ctx}: rotation");
            for (key, rf) in [
                ("world", ReferenceFrame::World),
                ("local", ReferenceFrame::Local),
                ("local_world_aligned", ReferenceFrame::LocalWorldAligned),
            ] {
                let j = frame_jacobian(&chain, &mut d, &q, frame, rf).transpose();
                let e = rel_err(j.as_slice(), &json_f64s(&c["J"][key]));
                assert!(e <= TOL, "{ctx}: J {key} differs by {e:e}");
            }
            let li = op_space_inertia_inverse(&chain, &mut d, &q, frame);
            let e = rel_err(li.transpose().as_slice(), &json_f64s(&c["lambda_inv"]));
            assert!(e <= TOL, "{ctx}: Λ⁻¹ differs by {e:e}");
            let u = Vector6::from_column_slice(&u);
            let jac = frame_jacobian(&chain, &mut d, &q, frame, ReferenceFrame::LocalWorldAligned).clone();
            let e = rel_err(&[tov_a2(&jac, &u)], &[c["tov_a2"].as_f64().unwrap()]);
            assert!(e <= TOL, "{ctx}: a² differs by {e:e}");
            let e = rel_err(&[effective_mass(&li, &u)], &[c["effective_mass"].as_f64().unwrap()]);
            assert!(e <= TOL, "{ctx}: m_e differs by {e:e}");
            checked += 1;
        }
    }
    assert_eq!(checked, 32);
}

fn f_names(v: &Value) -> Vec<&str> {
    v.as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect()
}

#[test]
fn reference_urdf_matches_pinocchio() {
    check_tree(&reference_tree(), "reference URDF");
}

#[test]
fn project_urdf_matches_pinocchio() {
    check_tree(&project_tree(), "project URDF");
}
