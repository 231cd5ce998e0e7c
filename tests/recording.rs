//! MCAP recordings read back with the `mcap` crate: topics and schemas, message
//! counts against the simulation log, decoded values, time order, the /tf tree,
//! the URDF on /robot_description, metadata and attachments; corruption detected;
//! two recordings of the same run byte-identical.

mod common;

use std::collections::{BTreeMap, HashMap};

use common::repo;
use foxglove::Decode;
use postgrasp::pipeline::{evaluate_run, RunResult, Setup};
use postgrasp::planning::Task;
use postgrasp::record::{write_recording, RecordingInputs, EPOCH_NS};
use postgrasp::sim::{simulate_run, SimOptions, SimResult};

/// An independent decoder for postgrasp's /joint_torques schema (three packed repeated doubles).
#[derive(Clone, PartialEq, prost::Message)]
struct JointTorquesMirror {
    #[prost(double, repeated, tag = "1")]
    applied: Vec<f64>,
    #[prost(double, repeated, tag = "2")]
    analytic: Vec<f64>,
    #[prost(double, repeated, tag = "3")]
    difference: Vec<f64>,
}

/// An independent decoder for the friction grasp's /grip schema.
#[derive(Clone, PartialEq, prost::Message)]
struct GripMirror {
    #[prost(double, repeated, tag = "1")]
    fingers: Vec<f64>,
    #[prost(double, repeated, tag = "2")]
    normal: Vec<f64>,
    #[prost(double, repeated, tag = "3")]
    tangential: Vec<f64>,
    #[prost(uint32, repeated, tag = "4")]
    points: Vec<u32>,
    #[prost(double, tag = "5")]
    slip_mm: f64,
    #[prost(double, tag = "6")]
    slip_deg: f64,
}

/// A friction grasp's recording (task 3, grasp 4 of scenes/paper_friction.toml):
/// `/grip` at the joint rate with the log's pad forces and slip; on `/scene`,
/// the pads as two cubes and one normal and one friction arrow per touching
/// pad, each arrow as long as its force times 5 mm/N.
#[test]
fn friction_recording_has_grip_topics_and_contact_arrows() {
    let dir = tempfile::tempdir().unwrap();
    let (_setup, _task, run, _analytic, path) = record_at(dir.path(), "f.mcap", 1e-3, "scenes/paper_friction.toml");
    let bytes = std::fs::read(&path).unwrap();
    let (mut grips, mut arrows, mut pads) = (Vec::new(), 0usize, 0usize);
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        match m.channel.topic.as_str() {
            "/grip" => grips.push((m.log_time, <GripMirror as prost::Message>::decode(&m.data[..]).unwrap())),
            "/scene" => {
                let u = foxglove::messages::SceneUpdate::decode(&m.data[..]).unwrap();
                for e in u.entities {
                    if e.id == "contact_forces" {
                        let t = (m.log_time - EPOCH_NS) as f64 * 1e-9;
                        let step = run.log.iter().find(|s| (s.t - t).abs() < 1e-9).expect("a logged step");
                        let g = step.grip.as_ref().unwrap();
                        let want: Vec<f64> = g
                            .pads
                            .iter()
                            .filter(|p| p.points > 0)
                            .flat_map(|p| [p.normal, p.tangential.norm()])
                            .filter(|f| *f >= 1e-9)
                            .map(|f| f * 0.005)
                            .collect();
                        let got: Vec<f64> = e.arrows.iter().map(|a| a.shaft_length).collect();
                        assert_eq!(got.len(), want.len());
                        for (a, b) in got.iter().zip(&want) {
                            assert!((a - b).abs() < 1e-12);
                        }
                        arrows += got.len();
                    }
                    if e.id == "pads" {
                        assert_eq!(e.cubes.len(), 2);
                        pads += 1;
                    }
                }
            }
            _ => {}
        }
    }
    assert_eq!(grips.len(), run.log.len().div_ceil(5));
    assert!(arrows > 100 && pads > 100, "{arrows} arrows, {pads} pad updates");
    for (t, g) in &grips {
        let k = (((t - EPOCH_NS) as f64 * 1e-9) / 1e-3).round() as usize;
        let step = run.log[k].grip.as_ref().unwrap();
        assert_eq!(g.normal, step.pads.iter().map(|p| p.normal).collect::<Vec<_>>());
        assert_eq!((g.slip_mm, g.slip_deg), (step.slip_mm, step.slip_deg));
        assert_eq!(g.fingers, step.fingers.to_vec());
    }
    // The object is squeezed during the task: both pads at 20 N there.
    assert!(grips.iter().any(|(_, g)| g.normal.iter().all(|n| (n - 20.0).abs() < 0.5) && g.points == [4, 4]));
}

fn record(dir: &std::path::Path, name: &str) -> (Setup, Task, SimResult, RunResult, std::path::PathBuf) {
    record_at(dir, name, 1e-3, "scenes/paper.toml")
}

fn record_at(
    dir: &std::path::Path,
    name: &str,
    dt: f64,
    scene: &str,
) -> (Setup, Task, SimResult, RunResult, std::path::PathBuf) {
    let setup = Setup::new(postgrasp::planning::Scene::from_file(&repo(scene)).unwrap(), None).unwrap();
    let task = Task::from_file(&repo("tasks/task3.toml")).unwrap();
    let g = &setup.scene.grasps[3];
    let mut opts = SimOptions::default();
    opts.world.dt = dt;
    let run = simulate_run(&setup, &task, g, &opts).unwrap();
    let analytic = evaluate_run(&setup, &task, g).unwrap();
    let path = dir.join(name);
    let visuals = setup.visuals(&[], postgrasp::model::MAX_TRIANGLES);
    let inputs = RecordingInputs::of(&setup, &task, Some(&analytic), &visuals);
    write_recording(&path, &inputs, &run).unwrap();
    (setup, task, run, analytic, path)
}

#[test]
fn recording_round_trip() {
    for (scene, urdf) in [
        ("scenes/paper.toml", "urdf/baxter.urdf"),
        ("scenes/panda.toml", "urdf/panda.urdf"),
        ("scenes/ur5.toml", "urdf/ur5.urdf"),
    ] {
        round_trip(scene, urdf);
    }
}

/// A recording of task 3, grasp 4 of `scene`, read back.
fn round_trip(scene: &str, urdf: &str) {
    let dir = tempfile::tempdir().unwrap();
    let (setup, _task, run, analytic, path) = record_at(dir.path(), "task3_g04.mcap", 1e-3, scene);
    let left = common::tmp_files(dir.path());
    assert!(left.is_empty(), "temp files left: {left:?}");
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("summary section");
    let topics: BTreeMap<String, (String, String, String)> = summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().unwrap();
            (c.topic.clone(), (s.name.clone(), s.encoding.clone(), c.message_encoding.clone()))
        })
        .collect();
    let want = [
        ("/robot_description", "std_msgs/msg/String", "ros2msg", "cdr"),
        ("/tf", "foxglove.FrameTransforms", "protobuf", "protobuf"),
        ("/scene", "foxglove.SceneUpdate", "protobuf", "protobuf"),
        ("/robot_geometry", "foxglove.SceneUpdate", "protobuf", "protobuf"),
        ("/joint_states", "foxglove.JointStates", "protobuf", "protobuf"),
        ("/events", "foxglove.Log", "protobuf", "protobuf"),
    ];
    for (topic, schema, enc, msg) in want {
        assert_eq!(topics.get(topic), Some(&(schema.to_string(), enc.to_string(), msg.to_string())), "{topic}");
    }
    for topic in ["/joint_torques", "/tracking_error", "/metrics"] {
        assert_eq!(topics[topic].1, "protobuf", "{topic}");
    }

    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut last_time = 0u64;
    let mut states = Vec::new();
    let mut torques = Vec::new();
    let mut tf_first = None;
    let mut description = None;
    let mut geometry = None;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert!(m.log_time >= last_time, "log times are in order");
        assert!(m.log_time >= EPOCH_NS);
        last_time = m.log_time;
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
        match m.channel.topic.as_str() {
            "/joint_states" => states.push(foxglove::messages::JointStates::decode(&m.data[..]).unwrap()),
            "/joint_torques" => torques.push(<JointTorquesMirror as prost::Message>::decode(&m.data[..]).unwrap()),
            "/tf" => {
                let tf = foxglove::messages::FrameTransforms::decode(&m.data[..]).unwrap();
                for t in &tf.transforms {
                    let q = t.rotation.as_ref().unwrap();
                    assert!(((q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) - 1.0).abs() < 1e-12, "unit quaternion");
                }
                let mut children = std::collections::HashSet::new();
                assert!(
                    tf.transforms.iter().all(|t| children.insert(t.child_frame_id.clone())),
                    "a frame with two parents"
                );
                if tf_first.is_none() {
                    tf_first = Some(tf);
                }
            }
            "/robot_description" => description = Some(m.data.to_vec()),
            "/robot_geometry" if geometry.is_none() => {
                geometry = Some(foxglove::messages::SceneUpdate::decode(&m.data[..]).unwrap());
            }
            _ => {}
        }
    }
    let n = run.log.len();
    assert_eq!(counts["/joint_states"], n.div_ceil(5));
    assert_eq!(counts["/joint_torques"], n.div_ceil(5));
    assert_eq!(counts["/tracking_error"], n.div_ceil(5));
    assert_eq!(counts["/tf"], n.div_ceil(10));
    assert_eq!(counts["/metrics"], analytic.waypoints.len());
    assert_eq!(counts["/robot_description"], 1);
    assert_eq!(counts["/robot_geometry"], n.div_ceil(1000), "the robot's shapes once a second");
    // The robot's primitives: as many boxes and cylinders as the URDF text has visuals of
    // each kind (counted here with roxmltree), each entity locked to a frame on /tf.
    let urdf_text = std::fs::read_to_string(repo(urdf)).unwrap();
    let doc = roxmltree::Document::parse(&urdf_text).unwrap();
    let visual_kind = |kind: &str| {
        doc.descendants()
            .filter(|n| n.has_tag_name("visual"))
            .flat_map(|v| v.descendants())
            .filter(|n| n.has_tag_name(kind))
            .count()
    };
    let geometry = geometry.expect("a /robot_geometry message");
    let cubes: usize = geometry.entities.iter().map(|e| e.cubes.len()).sum();
    // Stand-ins (orange) only for arm links without visuals.
    let orange = |c: &Option<foxglove::messages::Color>| c.as_ref().is_some_and(|c| c.r == 0.95 && c.g == 0.6);
    let urdf_cylinders: usize =
        geometry.entities.iter().map(|e| e.cylinders.iter().filter(|c| !orange(&c.color)).count()).sum();
    assert_eq!((cubes, urdf_cylinders), (visual_kind("box"), visual_kind("cylinder")));
    for link in setup.arm_links() {
        let name = &setup.tree.links[link].name;
        let e = geometry.entities.iter().find(|e| &e.frame_id == name);
        assert!(
            e.is_some_and(|e| e.cubes.len() + e.cylinders.len() + e.spheres.len() + e.triangles.len() > 0),
            "arm link {name} not drawn"
        );
    }
    let tf = tf_first.as_ref().unwrap();
    for e in &geometry.entities {
        assert!(e.frame_locked, "{}", e.id);
        assert!(tf.transforms.iter().any(|t| t.child_frame_id == e.frame_id), "{} has no /tf frame", e.frame_id);
    }
    assert_eq!(counts["/events"], run.phases.len(), "one event per phase");
    // Decoded values are the logged ones.
    let names = setup.chain.joint_names();
    for (k, js) in states.iter().enumerate() {
        let step = &run.log[5 * k];
        for (i, j) in js.joints.iter().enumerate() {
            assert_eq!(j.name, names[i]);
            assert_eq!((j.position, j.velocity, j.effort), (Some(step.q[i]), Some(step.v[i]), Some(step.tau[i])));
        }
    }
    for (k, t) in torques.iter().enumerate() {
        let step = &run.log[5 * k];
        assert_eq!(t.applied, step.tau);
        assert_eq!(t.analytic, step.tau_ff);
    }
    // Every /tf child frame reaches "world".
    let tf = tf_first.unwrap();
    let parent: HashMap<&str, &str> =
        tf.transforms.iter().map(|t| (t.child_frame_id.as_str(), t.parent_frame_id.as_str())).collect();
    for t in &tf.transforms {
        let mut f = t.child_frame_id.as_str();
        for _ in 0..100 {
            if f == "world" {
                break;
            }
            f = parent.get(f).unwrap_or_else(|| panic!("frame {f} has no parent"));
        }
        assert_eq!(f, "world", "{} reaches world", t.child_frame_id);
    }
    assert!(
        parent.contains_key(setup.scene.tool_frame.as_str())
            && parent.contains_key("object")
            && parent.contains_key("table")
    );
    // The layout's grid lies on a recorded frame, and that frame is the table's top face:
    // world -> table -> table_top composed gives the scene's table top height.
    let layout: serde_json::Value =
        serde_json::from_str(&postgrasp::record::layout_json(&setup.tree, &setup.chain)).unwrap();
    let grid_frame = layout["configById"]["3D!postgrasp"]["layers"]["grid"]["frameId"].as_str().unwrap();
    let z_of = |child: &str| {
        let t = tf.transforms.iter().find(|t| t.child_frame_id == child).unwrap();
        t.translation.as_ref().unwrap().z
    };
    assert_eq!(parent.get(grid_frame), Some(&"table"), "the grid's frame {grid_frame} is recorded, on the table");
    assert!((z_of("table") + z_of(grid_frame) - setup.scene.table.top()).abs() < 1e-12);
    // The URDF on /robot_description (CDR string) is the project's and parses.
    let d = description.unwrap();
    assert_eq!(&d[..4], &[0, 1, 0, 0], "CDR little-endian encapsulation");
    let len = u32::from_le_bytes([d[4], d[5], d[6], d[7]]) as usize;
    let text = std::str::from_utf8(&d[8..8 + len - 1]).unwrap();
    assert_eq!(text, urdf_text);
    postgrasp::model::RobotTree::from_urdf_str(text, "/robot_description").unwrap();
    // Metadata and attachments.
    let mut metadata = None;
    let mut attachments = Vec::new();
    for r in mcap::read::LinearReader::new(&bytes).unwrap() {
        match r.unwrap() {
            mcap::records::Record::Metadata(m) => metadata = Some(m),
            mcap::records::Record::Attachment { header, .. } => attachments.push(header.name),
            _ => {}
        }
    }
    let m = metadata.expect("metadata record");
    assert_eq!(m.name, "postgrasp");
    assert_eq!(m.metadata["task"], "task3");
    assert_eq!(m.metadata["grasp"], "4");
    assert_eq!(m.metadata["status"], "ok");
    attachments.sort();
    let mut want = vec![format!("{}.urdf", setup.tree.name), "scene.toml".into(), "task3.toml".into()];
    want.sort();
    assert_eq!(attachments, want);
}

/// Topic rates are in simulated time, whatever the control step: at dt = 0.5 ms
/// joint states still come every 5 ms, transforms every 10 ms, the scene every 0.5 s.
#[test]
fn recording_rates_follow_the_time_step() {
    let dir = tempfile::tempdir().unwrap();
    let (_, _, run, _, path) = record_at(dir.path(), "half_ms.mcap", 5e-4, "scenes/paper.toml");
    assert_eq!(run.summary.dt, 5e-4);
    let n = run.log.len();
    assert!(n > 25_000, "12.6 s at 2 kHz: {n} steps");
    let bytes = std::fs::read(&path).unwrap();
    let mut times: HashMap<String, Vec<u64>> = HashMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        times.entry(m.channel.topic.clone()).or_default().push(m.log_time);
    }
    for (topic, period_ns, every) in
        [("/joint_states", 5_000_000u64, 10usize), ("/tf", 10_000_000, 20), ("/scene", 500_000_000, 1000)]
    {
        let t = &times[topic];
        // The scene also gets a last update at the final step.
        let regular = if topic == "/scene" { &t[..t.len() - 1] } else { &t[..] };
        assert_eq!(regular.len(), n.div_ceil(every), "{topic}");
        for w in regular.windows(2) {
            assert_eq!(w[1] - w[0], period_ns, "{topic}: messages {period_ns} ns apart");
        }
    }
}

#[test]
fn corrupted_recording_is_rejected_and_files_are_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let (.., a) = record(dir.path(), "a.mcap");
    let (.., b) = record(dir.path(), "b.mcap");
    let bytes = std::fs::read(&a).unwrap();
    assert_eq!(bytes, std::fs::read(&b).unwrap(), "same run, byte-identical recordings");
    common::validate_mcap(&bytes).expect("the intact file is valid");
    // One flipped byte anywhere (64 positions across the file, first and last included) is reported.
    let n = bytes.len();
    for k in (0..64).map(|i| i * (n - 1) / 63).chain([n / 2]) {
        let mut bad = bytes.clone();
        bad[k] ^= 0x40;
        assert!(common::validate_mcap(&bad).is_err(), "a flipped byte at {k} of {n} was not reported");
    }
}

/// The committed Foxglove layouts (one per shipped robot) are the ones postgrasp
/// writes beside its recordings, and each plots only topics and fields that
/// recordings contain: every joint's applied and analytic torque, by index.
#[test]
fn layouts_refer_to_recorded_topics() {
    for (robot, scene) in [("baxter", "scenes/paper.toml"), ("panda", "scenes/panda.toml"), ("ur5", "scenes/ur5.toml")]
    {
        let setup = postgrasp::pipeline::Setup::new(postgrasp::planning::Scene::from_file(&repo(scene)).unwrap(), None)
            .unwrap();
        let name = postgrasp::record::layout_file(&setup.tree, &setup.chain, setup.scene.arm.as_deref());
        assert_eq!(name, format!("{robot}.layout.json"), "{scene}");
        let text = std::fs::read_to_string(repo("recordings").join(&name)).unwrap();
        assert_eq!(
            text,
            postgrasp::record::layout_json(&setup.tree, &setup.chain),
            "recordings/{name} is not what a recording of {scene} writes beside it"
        );
        check_layout(&text, setup.chain.nv(), robot);
    }
}

/// Layout files never collide: over every shipped scene, Baxter's right arm and
/// UFactory's xArm7 and a five-joint chain of the same URDF (the maker names its
/// xArm 5, 6 and 7 all `UF_ROBOT`), two setups that write the same file name
/// write the same layout; the xArm's two chains write two names.
#[test]
fn layouts_of_different_robots_have_different_names() {
    let dir = tempfile::tempdir().unwrap();
    let mut scenes: Vec<std::path::PathBuf> = std::fs::read_dir(repo("scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    scenes.sort();
    let paper = std::fs::read_to_string(repo("scenes/paper.toml")).unwrap();
    let right = paper
        .replace("left_", "right_")
        .replace("arm = \"left\"", "arm = \"right\"")
        .replace("../urdf/baxter.urdf", &repo("urdf/baxter.urdf").display().to_string());
    scenes.push(dir.path().join("right.toml"));
    std::fs::write(scenes.last().unwrap(), right).unwrap();
    let xarm_urdf = repo("tests/fixtures/reference/xarm_description/urdf/xarm7.urdf");
    let xarm = common::xarm7_scene(dir.path(), &xarm_urdf);
    let text = std::fs::read_to_string(&xarm).unwrap();
    assert!(text.contains("arm = \"xarm7\"") && text.contains("tool_frame = \"link_eef\""));
    let five = text
        .replace("arm = \"xarm7\"", "arm = \"xarm5\"")
        .replace("tool_frame = \"link_eef\"", "tool_frame = \"link5\"");
    let start =
        "start = { joint1 = 0.0, joint2 = 0.3, joint3 = 0.0, joint4 = 1.2, joint5 = 0.0, joint6 = 0.9, joint7 = 0.0 }";
    assert!(five.contains(start));
    let five = five.replace(start, "start = { joint1 = 0.0, joint2 = 0.3, joint3 = 0.0, joint4 = 1.2, joint5 = 0.0 }");
    scenes.push(xarm);
    scenes.push(dir.path().join("five.toml"));
    std::fs::write(scenes.last().unwrap(), five).unwrap();
    let mut seen: BTreeMap<String, (String, std::path::PathBuf)> = BTreeMap::new();
    for scene in &scenes {
        let s = postgrasp::planning::Scene::from_file(scene).unwrap_or_else(|e| panic!("{}: {e}", scene.display()));
        let setup = Setup::new(s, None).unwrap();
        let name = postgrasp::record::layout_file(&setup.tree, &setup.chain, setup.scene.arm.as_deref());
        let layout = postgrasp::record::layout_json(&setup.tree, &setup.chain);
        let (first, from) = seen.entry(name.clone()).or_insert((layout.clone(), scene.clone()));
        assert_eq!(*first, layout, "{name}: {} and {} write different layouts", from.display(), scene.display());
    }
    let names: Vec<&str> = seen.keys().map(String::as_str).collect();
    assert_eq!(
        names,
        [
            "UF_ROBOT_xarm5.layout.json",
            "UF_ROBOT_xarm7.layout.json",
            "baxter.layout.json",
            "panda.layout.json",
            "ur5.layout.json"
        ],
        "Baxter's two arms share one layout (their joints' labels drop the side)"
    );
}

fn check_layout(text: &str, joints: usize, robot: &str) {
    let layout: serde_json::Value = serde_json::from_str(text).unwrap();
    let configs = layout["configById"].as_object().unwrap();
    let urdf = &configs["3D!postgrasp"]["layers"]["robot"];
    assert_eq!(urdf["layerId"], "foxglove.Urdf", "{robot}");
    assert_eq!(urdf["sourceType"], "topic");
    assert_eq!(urdf["topic"], "/robot_description");
    // The display frame must be z-up: Foxglove draws the scene in it, and the tool
    // frame (z along the approach, pointing down) turned the picture upside down.
    assert_eq!(configs["3D!postgrasp"]["followTf"], "world");
    // Panel types Foxglove knows (the Log panel's type is "RosOut"), each panel of the tree configured.
    let known = ["3D", "Plot", "RosOut", "RawMessages", "StateTransitions", "Table"];
    for id in configs.keys() {
        let kind = id.split('!').next().unwrap();
        assert!(known.contains(&kind), "unknown panel type in {id}");
    }
    assert_eq!(configs["RosOut!events"]["topicToRender"], "/events");
    let mut stack = vec![&layout["layout"]];
    let mut placed = 0;
    while let Some(node) = stack.pop() {
        match node {
            serde_json::Value::String(id) => {
                assert!(configs.contains_key(id.as_str()), "{id} has no config");
                placed += 1;
            }
            serde_json::Value::Object(o) => stack.extend(["first", "second"].iter().filter_map(|k| o.get(*k))),
            other => panic!("unexpected layout node {other}"),
        }
    }
    assert_eq!(placed, configs.len(), "{robot}: every configured panel is in the tree");
    let fields: BTreeMap<&str, Vec<&str>> = [
        ("/joint_torques", vec!["applied", "analytic", "difference"]),
        ("/tracking_error", vec!["error", "max_abs"]),
        ("/grip", vec!["fingers", "normal", "tangential", "points", "slip_mm", "slip_deg"]),
    ]
    .into_iter()
    .collect();
    let mut indices = std::collections::BTreeSet::new();
    let mut n = 0;
    for (id, c) in configs {
        if !id.starts_with("Plot!") {
            continue;
        }
        for p in c["paths"].as_array().unwrap() {
            let v = p["value"].as_str().unwrap();
            let (topic, field) = v.split_once('.').unwrap();
            let (name, index) = field
                .split_once('[')
                .map_or((field, None), |(f, i)| (f, i.trim_end_matches(']').parse::<usize>().ok()));
            assert!(fields.get(topic).is_some_and(|f| f.contains(&name)), "{id}: {v}");
            if topic == "/grip" {
                assert!(index.is_none_or(|i| i < 2), "{v}: two pads");
                continue;
            }
            if let Some(i) = index {
                assert!(i < joints, "{robot}: {v} indexes past the {joints} joints");
                indices.insert(i);
            }
            n += 1;
        }
    }
    assert_eq!(n, 2 * joints + 1, "{robot}: applied and analytic torque per joint, and the tracking error");
    assert_eq!(indices.len(), joints, "{robot}: every joint plotted");
}

/// A sink that takes `room` bytes and then fails as a full disk does.
struct FullDisk {
    data: std::io::Cursor<Vec<u8>>,
    room: u64,
}

impl std::io::Write for FullDisk {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.data.position() + buf.len() as u64 > self.room {
            return Err(std::io::Error::from_raw_os_error(28));
        }
        self.data.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for FullDisk {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.data.seek(pos)
    }
}

/// A disk that fills while a recording is written (issue 25, item 15): the
/// error is the disk's ("No space left on device"), not the MCAP writer's
/// "attempted another write after a write method failed"; with room enough the
/// same sink takes the whole recording.
#[test]
fn a_full_disk_is_reported_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let (setup, task, run, analytic, path) = record(dir.path(), "whole.mcap");
    let whole = std::fs::metadata(&path).unwrap().len();
    let visuals = setup.visuals(&[], postgrasp::model::MAX_TRIANGLES);
    let inputs = RecordingInputs::of(&setup, &task, Some(&analytic), &visuals);
    for room in [0, 1000, whole / 2, whole - 1] {
        let sink = FullDisk { data: std::io::Cursor::new(Vec::new()), room };
        let err = postgrasp::record::write_recording_to(sink, &inputs, &run).err().expect("a full disk").to_string();
        assert!(err.contains("No space left on device"), "room {room} of {whole}: {err}");
    }
    let sink = FullDisk { data: std::io::Cursor::new(Vec::new()), room: whole };
    let sink = postgrasp::record::write_recording_to(sink, &inputs, &run).unwrap();
    assert_eq!(sink.data.into_inner(), std::fs::read(&path).unwrap(), "the same bytes as the file");
}

/// A base link inside the URDF tree (Baxter's `torso`, below the root `base`):
/// `/tf` is still one tree rooted at `world`, each frame with one parent, the
/// links above the base reached through inverted joints; the tool frame
/// composed along it equals the chain's FK at the logged q.
#[test]
fn a_base_inside_the_tree_gives_one_tf_tree() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo("scenes/paper.toml")).unwrap();
    let urdf = repo("urdf/baxter.urdf").display().to_string();
    let text = text
        .replace("base_frame = \"base\"", "base_frame = \"torso\"")
        .replace("\"../urdf/baxter.urdf\"", &format!("{urdf:?}"));
    assert!(text.contains("base_frame = \"torso\""));
    let scene_path = dir.path().join("scene.toml");
    std::fs::write(&scene_path, text).unwrap();
    let (setup, _task, run, _analytic, path) = record_at(dir.path(), "torso.mcap", 1e-3, scene_path.to_str().unwrap());
    assert_eq!(setup.chain.base_link, "torso");
    let bytes = std::fs::read(&path).unwrap();
    let m = mcap::MessageStream::new(&bytes).unwrap().map(Result::unwrap).find(|m| m.channel.topic == "/tf").unwrap();
    let tf = foxglove::messages::FrameTransforms::decode(&m.data[..]).unwrap();
    let mut parent: HashMap<&str, &foxglove::messages::FrameTransform> = HashMap::new();
    for t in &tf.transforms {
        assert!(parent.insert(t.child_frame_id.as_str(), t).is_none(), "{} has two parents", t.child_frame_id);
    }
    assert_eq!(parent["base"].parent_frame_id, "torso", "the URDF's root hangs below the base link");
    let pose = |t: &foxglove::messages::FrameTransform| {
        let (p, q) = (t.translation.as_ref().unwrap(), t.rotation.as_ref().unwrap());
        nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(p.x, p.y, p.z),
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
        )
    };
    // world_from_tool along the tree, against FK of the first logged step.
    let mut f = setup.scene.tool_frame.as_str();
    let mut x = nalgebra::Isometry3::identity();
    for _ in 0..100 {
        if f == "world" {
            break;
        }
        let t = parent.get(f).unwrap_or_else(|| panic!("frame {f} has no parent"));
        x = pose(t) * x;
        f = t.parent_frame_id.as_str();
    }
    assert_eq!(f, "world");
    let mut data = postgrasp::model::Data::new(&setup.chain);
    let tool = setup.chain.frame_id(&setup.scene.tool_frame).unwrap();
    let fk = postgrasp::kinematics::frame_placement(&setup.chain, &mut data, &run.log[0].q, tool);
    assert!((x.translation.vector - fk.translation.vector).norm() < 1e-9, "{x:?} against {fk:?}");
}

/// The triangles of a binary STL file with three distinct corners, counted
/// from its bytes (80-byte header, a u32 count, 50 bytes per triangle), not by
/// the loader postgrasp uses.
fn stl_triangles(path: &std::path::Path) -> usize {
    let b = std::fs::read(path).unwrap();
    let n = u32::from_le_bytes(b[80..84].try_into().unwrap()) as usize;
    assert_eq!(b.len(), 84 + 50 * n, "{} is a binary STL", path.display());
    (0..n)
        .filter(|k| {
            let t = &b[84 + 50 * k + 12..84 + 50 * k + 48];
            let (a, b, c) = (&t[0..12], &t[12..24], &t[24..36]);
            a != b && b != c && a != c
        })
        .count()
}

/// The xArm7 as its maker ships it (visuals are STL meshes only, named
/// `package://example-robot-data/...`): with its meshes beside the URDF, every
/// arm link is drawn from its own mesh, triangle for triangle; with the URDF
/// alone, every arm link gets a stand-in and the command warns once, naming
/// the files; `--mesh-path` finds them again.
#[test]
fn a_mesh_only_urdf_is_drawn_from_its_meshes_or_stand_ins() {
    let dir = tempfile::tempdir().unwrap();
    let fixture = repo("tests/fixtures/reference/xarm_description");
    let scene = common::xarm7_scene(dir.path(), &fixture.join("urdf").join("xarm7.urdf"));
    let scene_text = std::fs::read_to_string(&scene).unwrap().replace("model = \"friction\"", "model = \"fixed\"");
    std::fs::write(&scene, scene_text).unwrap();
    let out = dir.path().join("with");
    common::bin()
        .args(["simulate", "--task", "tasks/task1.toml", "--grasp", "4", "--scene"])
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .stderr(predicates::prelude::PredicateBooleanExt::not(predicates::str::contains("not drawn")));
    let bytes = std::fs::read(out.join("task1_g04.mcap")).unwrap();
    let geometry = |bytes: &[u8]| {
        let m = mcap::MessageStream::new(bytes)
            .unwrap()
            .map(Result::unwrap)
            .find(|m| m.channel.topic == "/robot_geometry")
            .unwrap();
        foxglove::messages::SceneUpdate::decode(&m.data[..]).unwrap()
    };
    let g = geometry(&bytes);
    for link in ["link_base", "link1", "link2", "link3", "link4", "link5", "link6", "link7"] {
        let e = g.entities.iter().find(|e| e.frame_id == link).unwrap_or_else(|| panic!("{link} not drawn"));
        assert_eq!(e.triangles.len(), 1, "{link}: one mesh");
        let stl = fixture.join(format!("meshes/xarm7/visual/{link}.stl"));
        assert_eq!(e.triangles[0].indices.len(), 3 * stl_triangles(&stl), "{link}: the STL's triangles");
    }
    // link_eef has no visual: a stand-in (the tool link of the chain).
    assert!(g.entities.iter().any(|e| e.frame_id == "link_eef" && e.spheres.len() + e.cylinders.len() == 1));

    // The URDF alone: stand-ins and one warning naming the files.
    let alone = dir.path().join("alone");
    std::fs::create_dir(&alone).unwrap();
    std::fs::copy(fixture.join("urdf").join("xarm7.urdf"), alone.join("xarm7.urdf")).unwrap();
    let scene2 = common::xarm7_scene(&alone, &alone.join("xarm7.urdf"));
    let scene2_text = std::fs::read_to_string(&scene2).unwrap().replace("model = \"friction\"", "model = \"fixed\"");
    std::fs::write(&scene2, scene2_text).unwrap();
    let run = |extra: &[&std::path::Path], out: &std::path::Path| {
        let mut c = common::bin();
        c.args(["simulate", "--task", "tasks/task1.toml", "--grasp", "4", "--scene"])
            .arg(&scene2)
            .arg("--out")
            .arg(out);
        for e in extra {
            c.arg("--mesh-path").arg(e);
        }
        let o = c.output().unwrap();
        assert!(o.status.success());
        (String::from_utf8(o.stderr).unwrap(), std::fs::read(out.join("task1_g04.mcap")).unwrap())
    };
    let (stderr, bytes) = run(&[], &alone.join("out"));
    assert_eq!(stderr.matches("warning").count(), 1, "{stderr}");
    assert!(stderr.contains("8 mesh file(s) not drawn") && stderr.contains("link_base.stl"), "{stderr}");
    let g = geometry(&bytes);
    for link in ["link_base", "link1", "link2", "link3", "link4", "link5", "link6", "link7", "link_eef"] {
        let e = g.entities.iter().find(|e| e.frame_id == link).unwrap_or_else(|| panic!("{link} not drawn"));
        assert!(e.triangles.is_empty() && e.cylinders.len() + e.spheres.len() >= 1, "{link}: a stand-in");
    }
    let (stderr, bytes) = run(&[&repo("tests/fixtures/reference")], &alone.join("out2"));
    assert!(!stderr.contains("not drawn"), "{stderr}");
    assert_eq!(geometry(&bytes).entities.iter().filter(|e| !e.triangles.is_empty()).count(), 8);
}

/// A COLLADA visual (the kind the makers' Panda and UR5 ship: unit 1 m, Z up,
/// top-level nodes with a matrix each) is read in metres with its node
/// transform applied: one triangle in a node moved by (0.1, 0, 0) m; the same
/// authored in centimetres (`<unit meter="0.01">`) without the move.
/// (mesh-loader 0.1.13 applies a non-metre unit to the vertices but not to a
/// node's translation, so that case is not tested; the makers' files have none.)
#[test]
fn a_collada_visual_is_read_in_metres_with_its_node_transform() {
    let dae = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 2 0 0 0 3 0</float_array>
        <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="n"><matrix>1 0 0 10 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#tri"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>"##;
    let dir = tempfile::tempdir().unwrap();
    let metres = dae
        .replace("<unit name=\"centimeter\" meter=\"0.01\"/>", "<unit name=\"meter\" meter=\"1\"/>")
        .replace("0 0 0 2 0 0 0 3 0", "0 0 0 0.02 0 0 0 0.03 0")
        .replace("1 0 0 10 0 1 0 0", "1 0 0 0.1 0 1 0 0");
    let centimetres = dae.replace("1 0 0 10 0 1 0 0", "1 0 0 0 0 1 0 0");
    for (text, want) in [
        (metres, [[0.1, 0.0, 0.0], [0.1, 0.03, 0.0], [0.12, 0.0, 0.0]]),
        (centimetres, [[0.0, 0.0, 0.0], [0.0, 0.03, 0.0], [0.02, 0.0, 0.0]]),
    ] {
        let path = dir.path().join("tri.dae");
        std::fs::write(&path, text).unwrap();
        let m = postgrasp::model::TriMesh::surface_from_file(&path, nalgebra::Vector3::repeat(1.0), 10).unwrap();
        assert_eq!(m.triangles.len(), 1);
        let mut got: Vec<[f64; 3]> = m.vertices.iter().map(|v| [v.x, v.y, v.z]).collect();
        got.sort_by(|a, b| a.partial_cmp(b).unwrap());
        for (g, w) in got.iter().zip(&want) {
            assert!(g.iter().zip(w).all(|(a, b)| (a - b).abs() < 1e-6), "{got:?} against {want:?}");
        }
    }
}

/// A finely tessellated sphere simplified for drawing keeps at most the
/// triangles asked for, no fewer than a quarter of them, and its vertices
/// within 5 % of the radius of the sphere it approximates.
#[test]
fn a_heavy_visual_mesh_is_simplified_close_to_its_surface() {
    let (r, n_lat, n_lon) = (0.1, 120usize, 240usize);
    let mut text = String::new();
    for i in 0..=n_lat {
        let th = std::f64::consts::PI * i as f64 / n_lat as f64;
        for j in 0..n_lon {
            let ph = 2.0 * std::f64::consts::PI * j as f64 / n_lon as f64;
            text += &format!("v {} {} {}\n", r * th.sin() * ph.cos(), r * th.sin() * ph.sin(), r * th.cos());
        }
    }
    let id = |i: usize, j: usize| i * n_lon + (j % n_lon) + 1;
    for i in 0..n_lat {
        for j in 0..n_lon {
            text += &format!(
                "f {} {} {}\nf {} {} {}\n",
                id(i, j),
                id(i + 1, j),
                id(i + 1, j + 1),
                id(i, j),
                id(i + 1, j + 1),
                id(i, j + 1)
            );
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sphere.obj");
    std::fs::write(&path, text).unwrap();
    let full = postgrasp::model::TriMesh::surface_from_file(&path, nalgebra::Vector3::repeat(1.0), 1_000_000).unwrap();
    assert!(full.triangles.len() > 50_000, "{}", full.triangles.len());
    let s = full.simplified(4000);
    assert!((1000..=4000).contains(&s.triangles.len()), "{} triangles", s.triangles.len());
    for v in &s.vertices {
        assert!((v.coords.norm() - r).abs() < 0.05 * r, "a vertex {} m from the centre", v.coords.norm());
    }
    assert_eq!(full.simplified(full.triangles.len()), full, "a mesh within the bound is unchanged");
}
