//! Arbitrary text and mutations of valid files fed to the URDF and TOML loaders:
//! they return an error or a value, never panic. Bounded case counts for CI.

mod common;

use common::repo;
use postgrasp::model::{Chain, ChainOptions, RobotTree};
use postgrasp::pipeline::Setup;
use postgrasp::planning::{Scene, Task};
use proptest::prelude::*;

fn valid(path: &str) -> String {
    std::fs::read_to_string(repo(path)).unwrap()
}

/// Replace `len` bytes at a relative position with `insert`, on char boundaries.
fn mutate(text: &str, at: f64, len: usize, insert: &str) -> String {
    let mut i = ((text.len() as f64) * at) as usize;
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    let mut j = (i + len).min(text.len());
    while !text.is_char_boundary(j) {
        j += 1;
    }
    format!("{}{}{}", &text[..i], insert, &text[j..])
}

fn load_urdf(text: &str) {
    if let Ok(tree) = RobotTree::from_urdf_str(text, "fuzz.urdf") {
        for tip in ["left_gripper", "right_gripper"] {
            if let Ok(chain) = Chain::new(&tree, "base", tip, &ChainOptions::default()) {
                let q = vec![0.1; chain.nv()];
                let mut d = postgrasp::Data::new(&chain);
                let _ = postgrasp::dynamics::crba(&chain, &mut d, &q);
                if let Ok(f) = chain.frame_id(tip) {
                    let u = nalgebra::Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
                    let _ = postgrasp::metrics::waypoint_bundle(&chain, &mut d, &q, &q, &q, f, &u);
                }
            }
        }
    }
}

fn pieces() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("1e-300".to_string()),
        Just("1e300".to_string()),
        Just("-0".to_string()),
        Just("<".to_string()),
        Just("\"".to_string()),
        Just("]".to_string()),
        Just("0 0 0".to_string()),
        "[ -~]{0,12}",
        any::<String>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn urdf_loader_never_panics_on_arbitrary_text(text in any::<String>()) {
        load_urdf(&text);
    }

    #[test]
    fn urdf_loader_never_panics_on_mutations(at in 0.0..1.0f64, len in 0usize..40, insert in pieces()) {
        load_urdf(&mutate(&valid("urdf/baxter.urdf"), at, len, &insert));
    }

    #[test]
    fn toml_loaders_never_panic(at in 0.0..1.0f64, len in 0usize..30, insert in pieces(), text in any::<String>()) {
        let _ = Task::from_toml(&text, "t", "fuzz.toml");
        let _ = Scene::from_toml(&text, "fuzz.toml", None);
        let t = mutate(&valid("tasks/task2.toml"), at, len, &insert);
        if let Ok(task) = Task::from_toml(&t, "t", "fuzz.toml") {
            let _ = task.state(task.duration() / 3.0, &postgrasp::spatial::Pose::identity());
        }
        let s = mutate(&valid("scenes/paper.toml"), at, len, &insert);
        if let Ok(scene) = Scene::from_toml(&s, "fuzz.toml", Some(repo("scenes"))) {
            let _ = Setup::new(scene, None);
        }
    }
}
