//! A Foxglove layout for a recorded robot: a 3D panel in the z-up `world`
//! frame with the robot from `/robot_description` (a URDF layer), the scene and
//! a grid at the table top; plots of applied against analytic torque for every
//! joint, in three panels; the tracking error; a friction grasp's slip and pad
//! forces; the phase events. Generated from
//! the robot's own joint names, so it fits any serial arm.
//!
//! A layout depends on the robot's name and its joints' labels only (nothing
//! of the scene: the grid is locked to the recordings' `table_top` frame), and
//! [`layout_name`] names it after what it depends on, so that two robots'
//! layouts never share a file name and two scenes of one robot share one file.

use serde_json::{json, Value};

/// Matplotlib's tab10 colours, one per joint (cycled).
const COLOURS: [&str; 10] =
    ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];

/// Short labels: the joint names without the prefix they all share up to an
/// underscore (Baxter's `left_s0` -> `s0`, the Panda's `panda_joint1` -> `joint1`).
#[must_use]
pub fn joint_labels(joints: &[&str]) -> Vec<String> {
    let cut = shared_prefix(joints).len();
    joints.iter().map(|j| j[cut..].to_string()).collect()
}

/// The joints of each torque panel: three groups, the last one the largest
/// (Baxter's 7: shoulder 2, elbow 2, wrist 3; a 6-joint arm: 2, 2, 2).
fn groups(n: usize) -> Vec<std::ops::Range<usize>> {
    if n < 3 {
        return std::iter::once(0..n).collect();
    }
    let k = n / 3;
    vec![0..k, k..2 * k, 2 * k..n]
}

fn plot(title: &str, paths: Vec<Value>) -> Value {
    json!({ "title": title, "paths": paths, "showLegend": true, "xAxisVal": "timestamp" })
}

/// The prefix that all of `joints` share up to an underscore (`left_` for
/// Baxter's left arm, `panda_` for the Panda; empty when there is none).
fn shared_prefix<'a>(joints: &[&'a str]) -> &'a str {
    let first = joints.first().copied().unwrap_or("");
    let mut cut = 0;
    for (i, c) in first.char_indices() {
        if c == '_' && joints.iter().all(|j| j.len() > i + 1 && j[..=i] == first[..=i]) {
            cut = i + 1;
        }
    }
    &first[..cut]
}

/// The file stem of the layout for recordings of the robot named `robot` in its
/// URDF, labelled `label` by the scene (`[robot] arm`), with `joints`: the
/// URDF's robot name, then `_<label>` when a label is given that says more
/// than the name or the joints' shared prefix already do (the Panda's `panda`,
/// Baxter's `left` and `right` add nothing: both arms' layouts are the same
/// file, since the joints' labels drop the prefix). So robots whose URDFs
/// share a robot name (UFactory's xArm 5, 6 and 7 are all `UF_ROBOT`) are kept
/// apart by their scenes' labels. Characters other than ASCII letters, digits,
/// `-`, `_` and `.` become `_`.
#[must_use]
pub fn layout_name(robot: &str, label: Option<&str>, joints: &[&str]) -> String {
    let prefix = shared_prefix(joints);
    let redundant = |l: &str| l.is_empty() || l == robot || prefix.strip_suffix('_') == Some(l);
    let name = match label {
        Some(l) if !redundant(l) => format!("{robot}_{l}"),
        _ => robot.to_string(),
    };
    let name: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() || "-_.".contains(c) { c } else { '_' }).collect();
    if name.is_empty() || name.starts_with('.') {
        format!("robot{name}")
    } else {
        name
    }
}

/// The layout for `robot` with `joints` (in the recording's order): the grid
/// on the `table_top` frame, the camera on a point 0.4 m in front of the base.
#[must_use]
pub fn foxglove_layout(robot: &str, joints: &[&str]) -> Value {
    let labels = joint_labels(joints);
    let mut configs = serde_json::Map::new();
    configs.insert(
        "3D!postgrasp".into(),
        json!({
            "followMode": "follow-pose",
            "followTf": "world",
            "scene": { "transforms": { "showLabel": false, "axisScale": 0.5 } },
            "transforms": {},
            "topics": { "/scene": { "visible": true }, "/robot_geometry": { "visible": false } },
            "layers": {
                "grid": {
                    "layerId": "foxglove.Grid", "instanceId": "grid", "label": "Grid", "visible": true,
                    "frameLocked": true, "frameId": "table_top", "size": 4, "divisions": 40, "lineWidth": 1,
                    "color": "#80808060", "position": [0, 0, 0], "rotation": [0, 0, 0], "order": 1
                },
                "robot": {
                    "layerId": "foxglove.Urdf", "instanceId": "robot",
                    "label": format!("{robot} (from /robot_description)"), "visible": true, "frameLocked": true,
                    "sourceType": "topic", "topic": "/robot_description", "url": "", "filePath": "",
                    "parameter": "", "framePrefix": "", "displayMode": "visual", "fallbackColor": "#b0b0b8",
                    "order": 2
                }
            },
            "cameraState": {
                "perspective": true, "distance": 2.6, "phi": 55, "thetaOffset": 200, "targetOffset": [0.4, 0, 0],
                "target": [0, 0, 0], "targetOrientation": [0, 0, 0, 1], "fovy": 45, "near": 0.01, "far": 100
            }
        }),
    );
    let mut panels = Vec::new();
    for (g, range) in groups(joints.len()).into_iter().enumerate() {
        let names: Vec<&str> = labels[range.clone()].iter().map(String::as_str).collect();
        let mut paths = Vec::new();
        for i in range {
            let colour = COLOURS[i % COLOURS.len()];
            for (field, line) in [("applied", None), ("analytic", Some(1))] {
                let mut p = json!({
                    "value": format!("/joint_torques.{field}[{i}]"), "enabled": true,
                    "timestampMethod": "receiveTime", "label": format!("{} {field}", labels[i]), "color": colour
                });
                if let Some(w) = line {
                    p["lineSize"] = json!(w);
                }
                paths.push(p);
            }
        }
        let id = format!("Plot!torques{}", g + 1);
        configs.insert(
            id.clone(),
            plot(&format!("{} torque (N·m; N if prismatic): applied vs analytic", names.join(", ")), paths),
        );
        panels.push(id);
    }
    configs.insert(
        "Plot!tracking".into(),
        plot(
            "tracking error (rad)",
            vec![json!({ "value": "/tracking_error.max_abs", "enabled": true, "timestampMethod": "receiveTime", "label": "max |q - q_ref|" })],
        ),
    );
    // The friction grasp's slip and pad forces (empty for a fixed grasp, which has no /grip).
    let series = |value: &str, label: &str, colour: &str| json!({ "value": value, "enabled": true, "timestampMethod": "receiveTime", "label": label, "color": colour });
    configs.insert(
        "Plot!slip".into(),
        plot(
            "friction grasp: object slip in the hand (mm, deg)",
            vec![
                series("/grip.slip_mm", "translation (mm)", COLOURS[0]),
                series("/grip.slip_deg", "rotation (deg)", COLOURS[1]),
            ],
        ),
    );
    configs.insert(
        "Plot!pads".into(),
        plot(
            "friction grasp: pad forces on the object (N)",
            vec![
                series("/grip.normal[0]", "+y pad normal", COLOURS[2]),
                series("/grip.normal[1]", "-y pad normal", COLOURS[3]),
                series("/grip.tangential[0]", "+y pad friction", COLOURS[4]),
                series("/grip.tangential[1]", "-y pad friction", COLOURS[5]),
            ],
        ),
    );
    panels.push("Plot!slip".into());
    panels.push("Plot!pads".into());
    configs.insert("RosOut!events".into(), json!({ "searchTerms": [], "minLogLevel": 1, "topicToRender": "/events" }));
    panels.push("Plot!tracking".into());
    // The plots in a column of pairs beside the 3D view and the events.
    let column = |ids: &[String]| -> Value {
        ids.iter().rev().fold(Value::Null, |acc, id| {
            if acc.is_null() {
                json!(id)
            } else {
                json!({ "first": id, "second": acc, "direction": "column" })
            }
        })
    };
    let half = panels.len().div_ceil(2);
    let plots = json!({ "first": column(&panels[..half]), "second": column(&panels[half..]), "direction": "column" });
    json!({
        "configById": configs,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": { "speed": 1.0 },
        "layout": {
            "first": { "first": "3D!postgrasp", "second": "RosOut!events", "direction": "column", "splitPercentage": 80 },
            "second": plots,
            "direction": "row",
            "splitPercentage": 55
        }
    })
}
