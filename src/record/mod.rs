//! MCAP recordings of simulated runs for Foxglove (and Lichtblick), written
//! with the foxglove SDK (protobuf Foxglove schemas, mcap underneath). The only
//! module that knows about foxglove/mcap.
//!
//! Topics (log time = simulation time in ns from a fixed epoch, [`EPOCH_NS`]).
//! Rates are in simulated time, each a whole number of control steps (derived
//! from the run's dt; the rates below are exact at dt = 1 ms and 0.5 ms).
//!
//! - `/robot_description` (`std_msgs/msg/String`, ros2msg + cdr): the URDF, once;
//! - `/tf` (`foxglove.FrameTransforms`, 100 Hz): every URDF joint's
//!   `parent_link -> child_link` at the logged q (re-rooted at the base link:
//!   for a base that is not the URDF's root, the joints above it as
//!   `child -> parent`, inverted), plus `world -> base`, `world -> object`,
//!   `world -> table`: one tree rooted at `world`;
//! - `/scene` (`foxglove.SceneUpdate`, 2 Hz): the table and the object (as its shape) locked to
//!   their frames, planned and actual tool paths as line strips (decimated);
//! - `/robot_geometry` (`foxglove.SceneUpdate`, 1 Hz): the URDF's
//!   visual boxes, cylinders, spheres and meshes (found and read as
//!   [`crate::model::RobotVisuals`] says, embedded as triangle lists), a stand-in
//!   where a mesh is missing, one entity per link locked to its frame: the
//!   robot for viewers that cannot load a URDF's meshes from a topic; hidden
//!   in the committed layout;
//! - `/joint_states` (`foxglove.JointStates`, 200 Hz): position, velocity, effort = applied τ;
//! - `/joint_torques` (200 Hz): `applied`, `analytic`, `difference`, one array entry per joint;
//! - `/tracking_error` (200 Hz): per-joint `q − q_ref` and its largest magnitude;
//! - `/metrics`: per analytic waypoint of the task, `tov_a2`, `effort`, `effective_mass`;
//! - `/events` (`foxglove.Log`): phase changes, grasp and release;
//! - friction grasp only: `/grip` (200 Hz): finger coordinates, each pad's normal
//!   and tangential force on the object, contact points, the object's slip in
//!   the hand (mm, deg); and on `/scene` at 20 Hz the entities `pads` (the
//!   simulated pad boxes) and `contact_forces` (an arrow per pad at its contact
//!   centre: the normal force in yellow, the friction force in magenta, 5 mm/N).
//!
//! An MCAP metadata record `postgrasp` (task, grasp, status, scene, version) and
//! the URDF, scene and task files as attachments are written first.

pub mod layout;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use foxglove::messages::{
    ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, JointState, JointStates,
    LinePrimitive, Log, Point3, Pose as FgPose, Quaternion, SceneEntity, SceneUpdate, SpherePrimitive, Timestamp,
    TriangleListPrimitive, Vector3 as FgVector3,
};
use foxglove::{Context, McapWriteOptions, PartialMetadata, Schema};

use crate::model::chain::joint_motion;
use crate::model::{quaternion_w_positive, Chain, RobotTree, TreeStep};
use crate::pipeline::RunResult;
use crate::planning::Task;
use crate::sim::SimResult;
use crate::spatial::Pose;

/// Log times start here (2017-07-14T02:40:00Z): a fixed epoch keeps files byte-identical.
pub const EPOCH_NS: u64 = 1_500_000_000_000_000_000;

pub use crate::error::RecordError;

#[derive(foxglove::Encode)]
struct JointTorques {
    /// Torque applied in the simulation (N·m), per joint in the arm's order.
    applied: Vec<f64>,
    /// Analytic feed-forward RNEA(q_ref, v_ref, a_ref) (N·m).
    analytic: Vec<f64>,
    /// applied − analytic (N·m).
    difference: Vec<f64>,
}

#[derive(foxglove::Encode)]
struct TrackingError {
    /// q − q_ref per joint (rad).
    error: Vec<f64>,
    /// max |q − q_ref| (rad).
    max_abs: f64,
}

#[derive(foxglove::Encode)]
struct GripMessage {
    /// Each finger's closing coordinate `[+y, −y]` (m).
    fingers: Vec<f64>,
    /// Each pad's normal force on the object (N).
    normal: Vec<f64>,
    /// Each pad's tangential (friction) force on the object, its magnitude (N).
    tangential: Vec<f64>,
    /// Each pad's contact points.
    points: Vec<u32>,
    /// The object's translation in the hand since the task began (mm).
    slip_mm: f64,
    /// Its rotation in the hand (deg).
    slip_deg: f64,
}

/// The simulated pads of a friction grasp, for drawing them.
#[derive(Clone, Copy, Debug)]
pub struct PadGeometry {
    /// A pad box's edge lengths (tool axes, m).
    pub size: nalgebra::Vector3<f64>,
    /// Tool z of its centre (m).
    pub z: f64,
}

impl PadGeometry {
    /// The pads of `gripper` when it holds by friction.
    #[must_use]
    pub fn of(gripper: &crate::planning::Gripper) -> Option<PadGeometry> {
        let (size, z) = gripper.pad_box();
        (gripper.model == crate::planning::GraspModel::Friction).then_some(PadGeometry { size, z })
    }
}

#[derive(foxglove::Encode)]
struct WaypointMetrics {
    /// Path parameter s = t/T of the task.
    s: f64,
    tov_a2: f64,
    effort: f64,
    effective_mass: f64,
}

/// Everything a recording needs besides the simulation log.
pub struct RecordingInputs<'a> {
    /// The robot's whole URDF tree (every link gets a frame on `/tf`).
    pub tree: &'a RobotTree,
    /// The simulated arm.
    pub chain: &'a Chain,
    /// The task.
    pub task: &'a Task,
    /// The scene file's text (attached).
    pub scene_text: &'a str,
    /// Where the scene came from.
    pub scene_source: &'a str,
    /// The table the object stands on.
    pub table: &'a crate::model::Table,
    /// The object (its shape is drawn; its pose comes from the log).
    pub object: &'a crate::model::ObjectSpec,
    /// The analytic run of the same task and grasp (for `/metrics` and the planned path).
    pub analytic: Option<&'a RunResult>,
    /// Simulation time at which the task starts (s).
    pub task_start: f64,
    /// The pads of a friction grasp (`None`: the object is fixed to the hand).
    pub pads: Option<PadGeometry>,
    /// `[robot] tool_offset`: the URDF frame the tool frame is fixed to, and
    /// the offset (a `/tf` child named `crate::pipeline::setup::TOOL_OFFSET_FRAME`).
    pub tool_offset: Option<(&'a str, Pose)>,
    /// What `/robot_geometry` draws of the robot.
    pub visuals: &'a crate::model::RobotVisuals,
}

impl<'a> RecordingInputs<'a> {
    /// The inputs of a recording of `task` in `setup`'s scene, with its
    /// `analytic` run: everything taken from the setup, the task starting after
    /// the approach, descent and hold.
    #[must_use]
    pub fn of(
        setup: &'a crate::pipeline::Setup,
        task: &'a Task,
        analytic: Option<&'a RunResult>,
        visuals: &'a crate::model::RobotVisuals,
    ) -> Self {
        let s = &setup.scene;
        RecordingInputs {
            tree: &setup.tree,
            chain: &setup.chain,
            task,
            scene_text: &s.source_text,
            scene_source: &s.source,
            table: &s.table,
            object: &s.object,
            analytic,
            task_start: s.timing.task_start(),
            pads: PadGeometry::of(&s.gripper),
            tool_offset: s.tool_offset.map(|o| (s.tool_frame.as_str(), o)),
            visuals,
        }
    }
}

fn ts(t: f64) -> Timestamp {
    let ns = EPOCH_NS + (t * 1e9).round() as u64;
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn ns(t: f64) -> u64 {
    EPOCH_NS + (t * 1e9).round() as u64
}

fn fg_vec(v: &nalgebra::Vector3<f64>) -> FgVector3 {
    FgVector3 { x: v.x, y: v.y, z: v.z }
}

fn fg_quat(p: &Pose) -> Quaternion {
    let q = quaternion_w_positive(p);
    Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }
}

fn fg_pose(p: &Pose) -> FgPose {
    FgPose { position: Some(fg_vec(&p.translation.vector)), orientation: Some(fg_quat(p)) }
}

fn transform(t: f64, parent: &str, child: &str, x: &Pose) -> FrameTransform {
    FrameTransform {
        timestamp: Some(ts(t)),
        parent_frame_id: parent.into(),
        child_frame_id: child.into(),
        translation: Some(fg_vec(&x.translation.vector)),
        rotation: Some(fg_quat(x)),
    }
}

/// CDR (little endian) of `std_msgs/msg/String`: encapsulation header, u32 length with NUL, bytes, NUL.
fn cdr_string(s: &str) -> Vec<u8> {
    let mut out = vec![0x00, 0x01, 0x00, 0x00];
    out.extend(((s.len() + 1) as u32).to_le_bytes());
    out.extend(s.as_bytes());
    out.push(0);
    out
}

fn line(points: &[nalgebra::Vector3<f64>], colour: Color) -> LinePrimitive {
    LinePrimitive {
        r#type: foxglove::messages::line_primitive::Type::LineStrip as i32,
        pose: Some(fg_pose(&Pose::identity())),
        thickness: 0.004,
        scale_invariant: false,
        points: points.iter().map(|p| Point3 { x: p.x, y: p.y, z: p.z }).collect(),
        color: Some(colour),
        colors: vec![],
        indices: vec![],
    }
}

/// One entity per link drawn ([`crate::model::RobotVisuals`]: the URDF's
/// visuals, meshes as triangle lists, stand-ins where meshes are missing),
/// locked to the link's frame.
fn robot_geometry(visuals: &crate::model::RobotVisuals, t: f64) -> Vec<SceneEntity> {
    visuals
        .links
        .iter()
        .map(|l| {
            let mut e = SceneEntity {
                timestamp: Some(ts(t)),
                frame_id: l.link.clone(),
                id: format!("robot/{}", l.link),
                frame_locked: true,
                ..SceneEntity::default()
            };
            for p in &l.parts {
                let [r, g, b, a] = p.rgba;
                add_solid(&mut e, &p.solid, &p.pose, Color { r, g, b, a });
            }
            e
        })
        .collect()
}

/// `solid` drawn in `entity` at `pose` in its frame: a cube, a cylinder along
/// z, a sphere, or the mesh as a triangle list (indexed, so each vertex is written once).
fn add_solid(entity: &mut SceneEntity, solid: &crate::model::Solid, pose: &Pose, colour: Color) {
    use crate::model::Solid;
    let pose = Some(fg_pose(pose));
    let color = Some(colour);
    match solid {
        Solid::Box { size } => entity.cubes.push(CubePrimitive { pose, size: Some(fg_vec(size)), color }),
        Solid::Cylinder { radius, length } => entity.cylinders.push(CylinderPrimitive {
            pose,
            size: Some(fg_vec(&nalgebra::Vector3::new(2.0 * radius, 2.0 * radius, *length))),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color,
        }),
        Solid::Sphere { radius } => entity.spheres.push(SpherePrimitive {
            pose,
            size: Some(fg_vec(&nalgebra::Vector3::repeat(2.0 * radius))),
            color,
        }),
        Solid::Mesh(mesh) => entity.triangles.push(TriangleListPrimitive {
            pose,
            points: mesh.vertices.iter().map(|v| Point3 { x: v.x, y: v.y, z: v.z }).collect(),
            color,
            colors: Vec::new(),
            indices: mesh.triangles.iter().flatten().copied().collect(),
        }),
    }
}

fn cube(size: &nalgebra::Vector3<f64>, colour: Color) -> CubePrimitive {
    CubePrimitive { pose: Some(fg_pose(&Pose::identity())), size: Some(fg_vec(size)), color: Some(colour) }
}

/// The Foxglove layout for recordings of `chain` (of the robot `tree`), as
/// pretty JSON: see [`layout::foxglove_layout`]. Written beside the recordings
/// as [`layout_file`].
#[must_use]
pub fn layout_json(tree: &RobotTree, chain: &Chain) -> String {
    let value = layout::foxglove_layout(&tree.name, &chain.joint_names());
    serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
}

/// The file name of [`layout_json`]'s layout, `<name>.layout.json`, where
/// `label` is the scene's `[robot] arm`: see [`layout::layout_name`].
#[must_use]
pub fn layout_file(tree: &RobotTree, chain: &Chain, label: Option<&str>) -> String {
    format!("{}.layout.json", layout::layout_name(&tree.name, label, &chain.joint_names()))
}

/// Write `run` as an MCAP file at `path` (via [`crate::output::tmp_path`], renamed when complete).
pub fn write_recording(path: &Path, inputs: &RecordingInputs, run: &SimResult) -> Result<(), RecordError> {
    let tmp = crate::output::tmp_path(path);
    let err = |m: String| RecordError { path: path.display().to_string(), message: m };
    crate::output::check_output_path(path).map_err(|e| err(e.0))?;
    let result = write_to(&tmp, inputs, run)
        .map_err(|e| err(e.to_string()))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| err(e.to_string())));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Control steps between two messages of a topic at `rate_hz` (at least 1).
#[must_use]
pub fn decimation(dt: f64, rate_hz: f64) -> usize {
    ((1.0 / (rate_hz * dt)).round() as usize).max(1)
}

/// Topic rates (Hz of simulated time).
const JOINT_RATE_HZ: f64 = 200.0;
const TF_RATE_HZ: f64 = 100.0;
const PATH_RATE_HZ: f64 = 50.0;
/// Rate of the pads and contact arrows on `/scene` (Hz).
const CONTACT_RATE_HZ: f64 = 20.0;
/// Length of a contact arrow per newton (m/N).
const CONTACT_ARROW_SCALE: f64 = 0.005;
const SCENE_RATE_HZ: f64 = 2.0;
/// `/robot_geometry`'s rate: its meshes make it the largest message (the xArm7's
/// eight STL meshes: 0.42 MB of a recording each time, compressed), and a
/// viewer that seeks clears what it drew (Foxglove Studio 1.48 redrew nothing
/// sent once at the start), so about once a second.
const GEOMETRY_RATE_HZ: f64 = 1.0;

type Res = Result<(), Box<dyn std::error::Error>>;

/// The recording's channels, registered once.
struct Channels {
    tf: foxglove::Channel<FrameTransforms>,
    scene: foxglove::Channel<SceneUpdate>,
    geometry: foxglove::Channel<SceneUpdate>,
    joint_states: foxglove::Channel<JointStates>,
    torques: foxglove::Channel<JointTorques>,
    tracking: foxglove::Channel<TrackingError>,
    metrics: foxglove::Channel<WaypointMetrics>,
    events: foxglove::Channel<Log>,
    grip: Option<foxglove::Channel<GripMessage>>,
}

impl Channels {
    fn new(ctx: &std::sync::Arc<Context>, grip: bool) -> Channels {
        Channels {
            tf: ctx.channel_builder("/tf").build::<FrameTransforms>(),
            scene: ctx.channel_builder("/scene").build::<SceneUpdate>(),
            geometry: ctx.channel_builder("/robot_geometry").build::<SceneUpdate>(),
            joint_states: ctx.channel_builder("/joint_states").build::<JointStates>(),
            torques: ctx.channel_builder("/joint_torques").build::<JointTorques>(),
            tracking: ctx.channel_builder("/tracking_error").build::<TrackingError>(),
            metrics: ctx.channel_builder("/metrics").build::<WaypointMetrics>(),
            events: ctx.channel_builder("/events").build::<Log>(),
            grip: grip.then(|| ctx.channel_builder("/grip").build::<GripMessage>()),
        }
    }
}

/// A file that remembers its first write error. The MCAP writer reports a
/// failed write only as "attempted another write after a write method failed"
/// on the next one, and the SDK's `log` drops errors; the recording's error is
/// this first one (a full disk: "No space left on device").
struct FirstError<W> {
    inner: W,
    first: std::sync::Arc<std::sync::Mutex<Option<std::io::Error>>>,
}

impl<W> FirstError<W> {
    fn keep<T>(&self, r: std::io::Result<T>) -> std::io::Result<T> {
        if let Err(e) = &r {
            if let Ok(mut first) = self.first.lock() {
                first.get_or_insert_with(|| std::io::Error::new(e.kind(), e.to_string()));
            }
        }
        r
    }
}

impl<W: std::io::Write> std::io::Write for FirstError<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let r = self.inner.write(buf);
        self.keep(r)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        let r = self.inner.flush();
        self.keep(r)
    }
}

impl<W: std::io::Seek> std::io::Seek for FirstError<W> {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        let r = self.inner.seek(pos);
        self.keep(r)
    }
}

fn write_to(tmp: &Path, inputs: &RecordingInputs, run: &SimResult) -> Res {
    let file = write_recording_to(File::create(tmp)?, inputs, run)?;
    file.sync_all()?;
    Ok(())
}

/// Write `run` as MCAP into any seekable `sink` (a file, an in-memory
/// `Cursor`) and hand it back, flushed. A failed write is reported as the
/// sink's first error (a full disk: "No space left on device"), not as the
/// MCAP writer's later "attempted another write after a write method failed".
pub fn write_recording_to<W>(
    sink: W,
    inputs: &RecordingInputs,
    run: &SimResult,
) -> Result<W, Box<dyn std::error::Error>>
where
    W: std::io::Write + std::io::Seek + Send + 'static,
{
    let first = std::sync::Arc::new(std::sync::Mutex::new(None));
    let result = write_sink(FirstError { inner: sink, first: first.clone() }, inputs, run);
    match first.lock().ok().and_then(|mut f| f.take()) {
        Some(e) => Err(e.into()),
        None => Ok(result?.inner),
    }
}

/// Write the recording into `file` and hand it back, flushed.
fn write_sink<W>(file: W, inputs: &RecordingInputs, run: &SimResult) -> Result<W, Box<dyn std::error::Error>>
where
    W: std::io::Write + std::io::Seek + Send + 'static,
{
    let ctx = Context::new();
    let file = BufWriter::new(file);
    let options = McapWriteOptions::new().compression(Some(foxglove::McapCompression::Zstd)).chunk_size(Some(1 << 20));
    let writer = ctx.mcap_writer_with_options(options).create(file)?;
    // Metadata and attachments before any schema or channel.
    write_metadata(&writer, inputs, run)?;
    let description = ctx
        .channel_builder("/robot_description")
        .message_encoding("cdr")
        .schema(Schema::new("std_msgs/msg/String", "ros2msg", b"string data".to_vec()))
        .build_raw()?;
    let channels = Channels::new(&ctx, run.log.iter().any(|s| s.grip.is_some()));
    description.log_with_meta(&cdr_string(&inputs.tree.urdf_text), PartialMetadata { log_time: Some(ns(0.0)) });
    write_steps(&channels, inputs, run);
    let file = writer.close()?;
    Ok(file.into_inner().map_err(|e| e.into_error())?)
}

fn write_metadata<W: std::io::Write + std::io::Seek + Send + 'static>(
    writer: &foxglove::McapWriterHandle<W>,
    inputs: &RecordingInputs,
    run: &SimResult,
) -> Res {
    let s = &run.summary;
    let mut meta = BTreeMap::new();
    meta.insert("postgrasp_version".to_string(), env!("CARGO_PKG_VERSION").to_string());
    meta.insert("task".to_string(), s.task.clone());
    meta.insert("grasp".to_string(), s.grasp.to_string());
    meta.insert("status".to_string(), s.status.label().to_string());
    meta.insert("scene".to_string(), inputs.scene_source.to_string());
    meta.insert("dt".to_string(), format!("{:e}", s.dt));
    meta.insert("max_tracking_error".to_string(), format!("{:e}", s.max_tracking_error));
    meta.insert("final_object_error".to_string(), format!("{:e}", s.final_object_error));
    writer.write_metadata("postgrasp", meta)?;
    let path_file = inputs.task.path.as_ref().map(|p| (p.file.clone(), p.text.as_bytes()));
    for (name, media, data) in [
        (&*format!("{}.urdf", inputs.tree.name), "application/xml", inputs.tree.urdf_text.as_bytes()),
        ("scene.toml", "application/toml", inputs.scene_text.as_bytes()),
        (&*format!("{}.toml", inputs.task.name), "application/toml", inputs.task.source_text.as_bytes()),
    ]
    .into_iter()
    .chain(path_file.as_ref().map(|(n, d)| (n.as_str(), "text/csv", *d)))
    {
        writer.attach(&foxglove::McapAttachment {
            log_time: EPOCH_NS,
            create_time: EPOCH_NS,
            name: name.to_string(),
            media_type: media.to_string(),
            data: std::borrow::Cow::Borrowed(data),
        })?;
    }
    Ok(())
}

/// Decimations of the topics at the run's dt.
struct Rates {
    joints: usize,
    tf: usize,
    path: usize,
    scene: usize,
    geometry: usize,
    contacts: usize,
}

fn write_steps(ch: &Channels, inputs: &RecordingInputs, run: &SimResult) {
    let dt = run.summary.dt;
    let rates = Rates {
        joints: decimation(dt, JOINT_RATE_HZ),
        tf: decimation(dt, TF_RATE_HZ),
        path: decimation(dt, PATH_RATE_HZ),
        scene: decimation(dt, SCENE_RATE_HZ),
        geometry: decimation(dt, GEOMETRY_RATE_HZ),
        contacts: decimation(dt, CONTACT_RATE_HZ),
    };
    let chain = inputs.chain;
    let names = chain.joint_names();
    // The tree re-rooted at the base link, once: each step with its joint's index in q (None: held at 0).
    let tree = inputs.tree;
    let tf_steps: Vec<(TreeStep, Option<usize>)> = tree
        .link_id(&chain.base_link)
        .map(|b| tree.walk_from(b))
        .unwrap_or_default()
        .into_iter()
        .map(|st| (st, names.iter().position(|n| *n == tree.joints[st.joint].name)))
        .collect();
    let planned: Vec<nalgebra::Vector3<f64>> = inputs
        .analytic
        .map(|a| a.waypoints.iter().map(|w| w.base_from_grasp.translation.vector).collect())
        .unwrap_or_default();
    let mut actual: Vec<nalgebra::Vector3<f64>> = Vec::new();
    let mut data = crate::model::Data::new(chain);
    let tool = chain.frame_id(&chain.tip_frame).ok();
    let mut last_phase = usize::MAX;
    let analytic_waypoints = inputs.analytic.map_or(&[][..], |a| &a.waypoints[..]);
    let mut next_metric = 0usize;
    for (k, step) in run.log.iter().enumerate() {
        let t = step.t;
        // The analytic waypoints of the task, interleaved in time order.
        while let Some(w) = analytic_waypoints.get(next_metric) {
            let tw = inputs.task_start + w.t;
            if tw > t + 1e-12 {
                break;
            }
            ch.metrics.log_with_time(
                &WaypointMetrics { s: w.s, tov_a2: w.tov_a2, effort: w.effort, effective_mass: w.effective_mass },
                ns(tw),
            );
            next_metric += 1;
        }
        if step.phase != last_phase {
            log_phase(ch, run, step);
            last_phase = step.phase;
        }
        if k % rates.joints == 0 {
            log_joints(ch, &names, step);
        }
        if k % rates.tf == 0 {
            log_tf(ch, inputs, &tf_steps, step);
        }
        if k % rates.path == 0 {
            if let Some(f) = tool {
                actual.push(crate::kinematics::frame_placement(chain, &mut data, &step.q, f).translation.vector);
            }
        }
        if k % rates.scene == 0 || k + 1 == run.log.len() {
            log_scene(ch, inputs, t, &planned, &actual);
        }
        if k % rates.geometry == 0 {
            let entities = robot_geometry(inputs.visuals, t);
            ch.geometry.log_with_time(&SceneUpdate { deletions: vec![], entities }, ns(t));
        }
        if let (Some(g), Some(f)) = (&step.grip, tool) {
            if k % rates.joints == 0 {
                log_grip(ch, step.t, g);
            }
            if k % rates.contacts == 0 {
                let tool_pose = crate::kinematics::frame_placement(chain, &mut data, &step.q, f);
                log_contacts(ch, inputs, t, &tool_pose, g);
            }
        }
    }
}

fn log_grip(ch: &Channels, t: f64, g: &crate::sim::GripStep) {
    if let Some(c) = &ch.grip {
        c.log_with_time(
            &GripMessage {
                fingers: g.fingers.to_vec(),
                normal: g.pads.iter().map(|p| p.normal).collect(),
                tangential: g.pads.iter().map(|p| p.tangential.norm()).collect(),
                points: g.pads.iter().map(|p| p.points as u32).collect(),
                slip_mm: g.slip_mm,
                slip_deg: g.slip_deg,
            },
            ns(t),
        );
    }
}

/// An arrow from `from` along `v` (shaft `scale` m per unit of |v|); `None` for a zero vector.
fn arrow(
    from: &nalgebra::Vector3<f64>,
    v: &nalgebra::Vector3<f64>,
    scale: f64,
    colour: Color,
) -> Option<ArrowPrimitive> {
    let n = v.norm();
    if n < 1e-9 {
        return None;
    }
    let rot = nalgebra::Rotation3::rotation_between(&nalgebra::Vector3::x(), &(v / n))
        .unwrap_or_else(|| nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), std::f64::consts::PI));
    let pose = Pose::from_parts(nalgebra::Translation3::from(*from), rot);
    Some(ArrowPrimitive {
        pose: Some(fg_pose(&pose)),
        shaft_length: n * scale,
        shaft_diameter: 0.004,
        head_length: 0.012,
        head_diameter: 0.01,
        color: Some(colour),
    })
}

/// The pads and their contact forces on `/scene`.
fn log_contacts(ch: &Channels, inputs: &RecordingInputs, t: f64, tool: &Pose, g: &crate::sim::GripStep) {
    let Some(pads) = inputs.pads else { return };
    let world = |id: &str| SceneEntity {
        timestamp: Some(ts(t)),
        frame_id: "world".into(),
        id: id.into(),
        frame_locked: false,
        ..SceneEntity::default()
    };
    let mut boxes = world("pads");
    for (d, s) in g.fingers.iter().zip([1.0, -1.0]) {
        let centre = nalgebra::Vector3::new(0.0, s * (d + pads.size.y / 2.0), pads.z);
        let pose = tool * Pose::from_parts(nalgebra::Translation3::from(centre), nalgebra::Rotation3::identity());
        boxes.cubes.push(CubePrimitive {
            pose: Some(fg_pose(&pose)),
            size: Some(fg_vec(&pads.size)),
            color: Some(Color { r: 0.15, g: 0.15, b: 0.15, a: 0.9 }),
        });
    }
    let mut forces = world("contact_forces");
    for p in g.pads.iter().filter(|p| p.points > 0) {
        let normal = p.direction * p.normal;
        forces.arrows.extend(arrow(&p.point, &normal, CONTACT_ARROW_SCALE, Color { r: 1.0, g: 0.85, b: 0.0, a: 1.0 }));
        forces.arrows.extend(arrow(
            &p.point,
            &p.tangential,
            CONTACT_ARROW_SCALE,
            Color { r: 0.9, g: 0.0, b: 0.9, a: 1.0 },
        ));
    }
    ch.scene.log_with_time(&SceneUpdate { deletions: vec![], entities: vec![boxes, forces] }, ns(t));
}

fn log_phase(ch: &Channels, run: &SimResult, step: &crate::sim::StepLog) {
    let t = step.t;
    let msg = format!("phase {} begins{}", run.phases[step.phase], if step.attached { " (object held)" } else { "" });
    ch.events.log_with_time(
        &Log { timestamp: Some(ts(t)), level: 2, message: msg, name: "postgrasp".into(), file: String::new(), line: 0 },
        ns(t),
    );
}

fn log_joints(ch: &Channels, names: &[&str], step: &crate::sim::StepLog) {
    let t = step.t;
    ch.joint_states.log_with_time(
        &JointStates {
            timestamp: Some(ts(t)),
            joints: names
                .iter()
                .enumerate()
                .map(|(i, n)| JointState {
                    name: n.to_string(),
                    position: Some(step.q[i]),
                    velocity: Some(step.v[i]),
                    acceleration: None,
                    effort: Some(step.tau[i]),
                })
                .collect(),
        },
        ns(t),
    );
    let difference: Vec<f64> = step.tau.iter().zip(&step.tau_ff).map(|(a, b)| a - b).collect();
    ch.torques
        .log_with_time(&JointTorques { applied: step.tau.clone(), analytic: step.tau_ff.clone(), difference }, ns(t));
    let error: Vec<f64> = step.q.iter().zip(&step.q_ref).map(|(a, b)| a - b).collect();
    let max_abs = error.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    ch.tracking.log_with_time(&TrackingError { error, max_abs }, ns(t));
}

/// `/tf` at `step`: `world` to the base, object and table (the table's centre;
/// `table_top` the centre of its top face, where the layout's grid lies), then `steps` (the
/// tree re-rooted at the base link, so that every frame has one parent and
/// reaches `world` for any base link; above it, the joints inverted).
fn log_tf(ch: &Channels, inputs: &RecordingInputs, steps: &[(TreeStep, Option<usize>)], step: &crate::sim::StepLog) {
    let t = step.t;
    let tree = inputs.tree;
    let table_pose =
        Pose::from_parts(nalgebra::Translation3::from(inputs.table.position), nalgebra::Rotation3::identity());
    let mut transforms = vec![
        transform(t, "world", &inputs.chain.base_link, &Pose::identity()),
        transform(t, "world", "object", &step.base_from_object),
        transform(t, "world", "table", &table_pose),
        transform(t, "table", "table_top", &Pose::translation(0.0, 0.0, 0.5 * inputs.table.size.z)),
    ];
    for (st, qi) in steps {
        let j = &tree.joints[st.joint];
        let x = j.origin * joint_motion(j.kind, &j.axis, qi.map_or(0.0, |i| step.q[i]));
        let x = if st.up { x.inverse() } else { x };
        transforms.push(transform(t, &tree.links[st.from].name, &tree.links[st.to].name, &x));
    }
    if let Some((parent, offset)) = &inputs.tool_offset {
        transforms.push(transform(t, parent, crate::pipeline::setup::TOOL_OFFSET_FRAME, offset));
    }
    ch.tf.log_with_time(&FrameTransforms { transforms }, ns(t));
}

fn log_scene(
    ch: &Channels,
    inputs: &RecordingInputs,
    t: f64,
    planned: &[nalgebra::Vector3<f64>],
    actual: &[nalgebra::Vector3<f64>],
) {
    let entity = |id: &str, frame: &str| SceneEntity {
        timestamp: Some(ts(t)),
        frame_id: frame.into(),
        id: id.into(),
        frame_locked: true,
        ..SceneEntity::default()
    };
    let mut table = entity("table", "table");
    table.cubes.push(cube(&inputs.table.size, Color { r: 0.55, g: 0.4, b: 0.25, a: 1.0 }));
    let mut object = entity("object", "object");
    add_solid(&mut object, &inputs.object.solid, &Pose::identity(), Color { r: 0.2, g: 0.4, b: 0.9, a: 0.9 });
    let mut paths = entity("paths", "world");
    paths.lines.push(line(planned, Color { r: 0.1, g: 0.8, b: 0.1, a: 1.0 }));
    paths.lines.push(line(actual, Color { r: 0.9, g: 0.2, b: 0.2, a: 1.0 }));
    ch.scene.log_with_time(&SceneUpdate { deletions: vec![], entities: vec![table, object, paths] }, ns(t));
}
