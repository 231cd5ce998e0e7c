//! Every file in tests/corpus/ is rejected with a message naming the problem,
//! by the library and by the real binary (exit 2, no panic, no output file).

mod common;

use assert_cmd::Command;
use common::{corpus, repo};
use postgrasp::model::{Chain, ChainOptions, RobotTree};

fn load(path: &str) -> Result<Chain, postgrasp::Error> {
    let tree = RobotTree::from_file(path)?;
    Chain::new(&tree, "base", "left_gripper", &ChainOptions::default())
}

#[test]
fn bad_urdfs_are_rejected_by_the_library() {
    for case in corpus("urdf") {
        let (path, expect) = (case.path.display().to_string(), case.expect);
        let err = load(&path).expect_err(&path).to_string();
        assert!(err.contains(&path), "{path}: message does not name the file: {err}");
        for e in &expect {
            assert!(err.contains(e.as_str()), "{path}: message lacks '{e}': {err}");
        }
    }
}

fn input_csv(dir: &std::path::Path) -> std::path::PathBuf {
    let joints = ["left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"];
    let header: Vec<String> =
        ["q_", "v_", "a_"].iter().flat_map(|p| joints.iter().map(move |j| format!("{p}{j}"))).collect();
    let path = dir.join("in.csv");
    std::fs::write(&path, format!("{}\n{}\n", header.join(","), vec!["0.1"; 21].join(","))).unwrap();
    path
}

#[test]
fn bad_urdfs_are_rejected_by_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let input = input_csv(dir.path());
    for case in corpus("urdf") {
        let (path, expect) = (case.path.display().to_string(), case.expect);
        let out = dir.path().join("out.csv");
        let assert = Command::cargo_bin("postgrasp")
            .unwrap()
            .args(["dynamics", "--urdf", &path, "--arm", "left", "--input"])
            .arg(&input)
            .arg("--output")
            .arg(&out)
            .assert();
        let output = assert.get_output();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{path}: exit code, stderr: {stderr}");
        assert!(!stderr.contains("panicked"), "{path}: {stderr}");
        for e in &expect {
            assert!(stderr.contains(e.as_str()), "{path}: stderr lacks '{e}': {stderr}");
        }
        assert!(!out.exists(), "{path}: left an output file");
        let left = common::tmp_files(dir.path());
        assert!(left.is_empty(), "{path}: temp files left: {left:?}");
    }
}

#[test]
fn unreadable_urdf_is_named() {
    let err = load("/nonexistent/robot.urdf").unwrap_err().to_string();
    assert!(err.contains("/nonexistent/robot.urdf") && err.contains("cannot read"), "{err}");
}

#[test]
fn arm_whose_joints_are_missing() {
    // A valid URDF without Baxter's arm: the chain base -> left_gripper cannot be built.
    let text = "<robot name='r'><link name='base'/><link name='torso'/><joint name='t' type='fixed'><parent link='base'/><child link='torso'/></joint></robot>";
    let tree = RobotTree::from_urdf_str(text, "small.urdf").unwrap();
    let err = Chain::new(&tree, "base", "left_gripper", &ChainOptions::default()).unwrap_err().to_string();
    assert!(err.contains("small.urdf") && err.contains("'left_gripper'"), "{err}");
    // A massless moving body would make M singular: refused when the chain is built.
    let text = "<robot name='r'><link name='base'/><link name='l'/><joint name='j' type='continuous'><parent link='base'/><child link='l'/><axis xyz='0 0 1'/></joint></robot>";
    let tree = RobotTree::from_urdf_str(text, "massless.urdf").unwrap();
    let err = Chain::new(&tree, "base", "l", &ChainOptions::default()).unwrap_err().to_string();
    assert!(err.contains("joint 'j'") && err.contains("singular"), "{err}");
}

fn run_evaluate(args: &[&str], out: &std::path::Path) -> std::process::Output {
    Command::cargo_bin("postgrasp")
        .unwrap()
        .current_dir(repo("."))
        .arg("evaluate")
        .args(args)
        .arg("--quiet")
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// Scene and task files in tests/corpus/{scene,task}: exit 2, a message naming the file and field, no output.
#[test]
fn bad_scene_and_task_files_are_rejected_by_the_binary() {
    for (dir, flag) in [("scene", "--scene"), ("task", "--task")] {
        for case in corpus(dir) {
            let (path, expect) = (case.path.display().to_string(), case.expect);
            let tmp = tempfile::tempdir().unwrap();
            let out = tmp.path().join("out");
            let o = run_evaluate(&[flag, &path], &out);
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{path}: {stderr}");
            assert!(!stderr.contains("panicked"), "{path}: {stderr}");
            let file = std::path::Path::new(&path).file_name().unwrap().to_string_lossy().into_owned();
            assert!(
                stderr.contains(&file) || expect.iter().any(|e| e.contains("nope.urdf")),
                "{path}: names the file: {stderr}"
            );
            for e in &expect {
                assert!(stderr.contains(e.as_str()), "{path}: lacks '{e}': {stderr}");
            }
            assert!(!out.join("report/summary.json").exists(), "{path}: wrote a summary");
        }
    }
}

/// Bad command lines: unknown task file, unknown grasp, contradictory or malformed flags.
#[test]
fn bad_command_lines_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    for (args, expect) in [
        (vec!["--task", "tasks/no_such_task.toml"], "tasks/no_such_task.toml"),
        (vec!["--grasps", "0"], "no grasp 0"),
        (vec!["--grasps", "x"], "invalid"),
        (vec!["--task", "tasks/task1.toml", "--task", "tasks/task1.toml"], "two tasks are named 'task1'"),
        (vec!["--gravity", "sideways"], "invalid value"),
    ] {
        let o = run_evaluate(&args, tmp.path());
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expect) && !stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// A two-joint arm, and links off it with inconsistent inertias: one fixed to
/// the base (an antenna on a mobile base) and one behind a joint that the
/// chain does not move (a second arm).
const ARM_WITH_BAD_LINKS_OFF_IT: &str = r#"<robot name="t">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.1 0 0"/><mass value="1.0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.1 0 0"/><mass value="1.0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="left_gripper"/>
  <link name="antenna"><inertial><mass value="0.01"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="1e-6"/></inertial></link>
  <link name="other_arm"><inertial><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
  <joint name="tool" type="fixed"><parent link="l2"/><child link="left_gripper"/></joint>
  <joint name="mount" type="fixed"><parent link="base"/><child link="antenna"/><origin xyz="0 0.2 0.1"/></joint>
  <joint name="other" type="revolute"><parent link="base"/><child link="other_arm"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
</robot>"#;

/// Links that no moving body of the chain carries may have an inconsistent
/// inertia: the chain loads, names each with its file, line and fault, and its
/// dynamics equal those of the same arm without them (their inertia is unused).
#[test]
fn bad_inertias_off_the_arm_are_warnings_that_change_nothing() {
    let tree = RobotTree::from_urdf_str(ARM_WITH_BAD_LINKS_OFF_IT, "mobile.urdf").unwrap();
    let chain = Chain::new(&tree, "base", "left_gripper", &ChainOptions::default()).unwrap();
    assert_eq!(chain.warnings.len(), 2, "{:?}", chain.warnings);
    assert!(
        chain.warnings[0].contains("mobile.urdf:8: link 'antenna'")
            && chain.warnings[0].contains("not positive definite"),
        "{}",
        chain.warnings[0]
    );
    assert!(
        chain.warnings[1].contains("mobile.urdf:10: link 'other_arm'")
            && chain.warnings[1].contains("triangle inequality"),
        "{}",
        chain.warnings[1]
    );
    let off_links = ARM_WITH_BAD_LINKS_OFF_IT.find("  <link name=\"antenna\">").unwrap()
        ..ARM_WITH_BAD_LINKS_OFF_IT.find("  <joint name=\"j1\"").unwrap();
    let off_joints = ARM_WITH_BAD_LINKS_OFF_IT.find("  <joint name=\"mount\"").unwrap()
        ..ARM_WITH_BAD_LINKS_OFF_IT.find("</robot>").unwrap();
    let bare = format!(
        "{}{}</robot>",
        &ARM_WITH_BAD_LINKS_OFF_IT[..off_links.start],
        &ARM_WITH_BAD_LINKS_OFF_IT[off_links.end..off_joints.start]
    );
    let bare_tree = RobotTree::from_urdf_str(&bare, "bare.urdf").unwrap();
    let bare_chain = Chain::new(&bare_tree, "base", "left_gripper", &ChainOptions::default()).unwrap();
    assert!(bare_chain.warnings.is_empty());
    assert_eq!(bare_tree.links.len() + 2, tree.links.len(), "{bare}");
    let (q, v, a) = ([0.3, -0.4], [0.5, 1.0], [-1.0, 2.0]);
    let (mut data, mut bare_data) = (postgrasp::model::Data::new(&chain), postgrasp::model::Data::new(&bare_chain));
    let tau = postgrasp::dynamics::rnea(&chain, &mut data, &q, &v, &a).clone();
    assert_eq!(&tau, postgrasp::dynamics::rnea(&bare_chain, &mut bare_data, &q, &v, &a));
    assert!(tau.norm() > 0.1, "{tau}");
    // The binary: a warning on stderr, exit 0, the output written.
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("mobile.urdf");
    std::fs::write(&urdf, ARM_WITH_BAD_LINKS_OFF_IT).unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "q_j1,q_j2,v_j1,v_j2,a_j1,a_j2\n0.3,-0.4,0.5,1,-1,2\n").unwrap();
    let out = dir.path().join("out.csv");
    let output = Command::cargo_bin("postgrasp")
        .unwrap()
        .args(["dynamics", "--urdf"])
        .arg(&urdf)
        .args(["--arm", "left", "--input"])
        .arg(&input)
        .arg("--output")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("warning:") && stderr.contains("'antenna'") && stderr.contains("'other_arm'"), "{stderr}");
    assert!(out.exists());
}
