//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use nalgebra::{DMatrix, Vector3};
use postgrasp::model::{Chain, ChainOptions, RobotTree};
use proptest::prelude::*;

pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Rethink's reference URDF, beside the clone in ../shared.
pub fn reference_urdf() -> PathBuf {
    repo("../shared/reference/baxter_description/urdf/baxter.urdf")
}

pub fn project_tree() -> RobotTree {
    RobotTree::from_file(repo("urdf/baxter.urdf")).expect("project URDF loads")
}

pub fn reference_tree() -> RobotTree {
    RobotTree::from_file(reference_urdf()).expect("reference URDF loads")
}

pub fn arm_chain(tree: &RobotTree, side: &str) -> Chain {
    Chain::new(tree, "base", &format!("{side}_gripper"), &ChainOptions::default()).expect("arm chain")
}

/// Max |a - b| / max(1, |b|) over all entries.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / y.abs().max(1.0)).fold(0.0, f64::max)
}

pub fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |acc, x| acc.max(x.abs()))
}

/// A state (q within the limits, v, a) for a 7-joint Baxter arm.
pub fn baxter_state() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    let chain = arm_chain(&project_tree(), "left");
    let q: Vec<_> = chain.bodies.iter().map(|b| b.limit.lower..b.limit.upper).collect();
    (q, prop::collection::vec(-2.0..2.0f64, 7), prop::collection::vec(-5.0..5.0f64, 7))
}

pub fn vec3(v: &[f64]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

/// A JSON number, array of numbers, or array of rows, flattened row-major.
pub fn json_f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .flat_map(|x| match x {
            serde_json::Value::Array(row) => row.iter().map(|y| y.as_f64().unwrap()).collect::<Vec<_>>(),
            other => vec![other.as_f64().unwrap()],
        })
        .collect()
}

/// The real `postgrasp` binary, run from the repository root.
pub fn bin() -> assert_cmd::Command {
    let mut c = assert_cmd::Command::cargo_bin("postgrasp").unwrap();
    c.current_dir(repo("."));
    c
}
