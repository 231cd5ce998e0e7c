//! The scene file: robot, table, object, grasp set, solver and controller settings.
//! SI units; unknown keys are an error. See `scenes/paper.toml` for every key.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Translation3, Vector3};
use serde::Deserialize;

use crate::error::Error;
use crate::kinematics::ik::IkSettings;
use crate::model::{ObjectSpec, Solid, Table};
use crate::planning::grasp::Grasp;
use crate::planning::limits::Limits;
use crate::planning::{check_finite, field_err, parse_toml};
use crate::spatial::{pose_from_xyz_rpy, Pose, SpatialInertia};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    #[serde(default)]
    description: String,
    robot: RobotFile,
    table: TableFile,
    object: ObjectFile,
    grasps: GraspsFile,
    #[serde(default)]
    ik: IkSettings,
    #[serde(default)]
    controller: ControllerSettings,
    #[serde(default)]
    timing: Timing,
    gripper: Option<crate::planning::Gripper>,
    #[serde(default)]
    grasp_space: crate::planning::GraspSpace,
    #[serde(default)]
    safety: Safety,
    #[serde(default)]
    checks: crate::planning::checks::ChecksSpec,
}

/// `[safety]`: the body regions the permissible speed near people is computed
/// for (ISO/TS 15066 transient contact, [`crate::metrics::safety`]).
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Safety {
    /// Regions (default: every region that allows transient contact).
    pub regions: Vec<crate::metrics::safety::BodyRegion>,
    /// Permissible transient force over the quasi-static limit (default 2).
    pub transient_factor: f64,
}

impl Default for Safety {
    fn default() -> Self {
        Safety {
            regions: crate::metrics::safety::REGIONS.iter().filter(|r| r.transient).map(|r| r.region).collect(),
            transient_factor: 2.0,
        }
    }
}

impl Safety {
    fn validate(&self) -> Result<(), (&'static str, String)> {
        if self.regions.is_empty() {
            return Err(("safety.regions", "name at least one body region".into()));
        }
        if let Some(r) = self.regions.iter().find(|r| !r.limits().transient) {
            return Err((
                "safety.regions",
                format!("'{}' allows no transient contact (ISO/TS 15066 Table A.2): leave it out", r.limits().name),
            ));
        }
        if !(self.transient_factor.is_finite() && self.transient_factor > 0.0) {
            return Err(("safety.transient_factor", format!("must be positive, got {:?}", self.transient_factor)));
        }
        Ok(())
    }
}

/// Durations of the phases around the task (`[timing]`, s), all minimum jerk.
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Timing {
    /// Joint-space move from the start posture to the pre-grasp.
    pub approach: f64,
    /// Straight descent from the pre-grasp to the grasp.
    pub descend: f64,
    /// Pause with the gripper closed before the task, and after release.
    pub hold: f64,
    /// Straight retreat by the pre-grasp distance along the approach axis (tool −z) after release.
    pub retreat: f64,
}

impl Default for Timing {
    fn default() -> Self {
        Timing { approach: 3.0, descend: 1.5, hold: 0.3, retreat: 1.5 }
    }
}

impl Timing {
    /// When the task's motion starts in a simulated run: after the approach,
    /// the descent and the hold with the gripper closed (s).
    #[must_use]
    pub fn task_start(&self) -> f64 {
        self.approach + self.descend + self.hold
    }

    /// A simulated run's length with a task of `duration` s: to the task's
    /// start, the task, the hold after release and the retreat (s).
    #[must_use]
    pub fn total(&self, duration: f64) -> f64 {
        self.task_start() + duration + self.hold + self.retreat
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    urdf: String,
    /// A label (it names the Foxglove layout: `record::layout::layout_name`); for Baxter,
    /// `left` or `right` also names the default tool frame `<arm>_gripper`.
    arm: Option<String>,
    base_frame: Option<String>,
    tool_frame: Option<String>,
    tool_offset: Option<OffsetFile>,
    #[serde(default)]
    mesh_path: Vec<String>,
    #[serde(default = "yes")]
    gravity: bool,
    start: toml::Table,
}

/// `tool_offset = { xyz = [...], rpy = [...] }`: a fixed transform (m, rad), each part optional.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OffsetFile {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

fn yes() -> bool {
    true
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TableFile {
    size: [f64; 3],
    position: [f64; 3],
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    /// `box` (default), `cylinder`, `sphere` or `mesh`.
    #[serde(default)]
    shape: Option<String>,
    /// A box's edge lengths.
    size: Option<[f64; 3]>,
    /// A cylinder's or a sphere's radius.
    radius: Option<f64>,
    /// A cylinder's length along its axis (object z).
    length: Option<f64>,
    /// A mesh file (OBJ, STL), relative to the scene.
    mesh: Option<PathBuf>,
    /// The mesh's coordinates times this (default 1: the file is in metres).
    scale: Option<f64>,
    /// Mass (kg), or `density` (kg/m³): exactly one.
    mass: Option<f64>,
    density: Option<f64>,
    position: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
    /// `[ixx, iyy, izz, ixy, ixz, iyz]` about the CoM, object axes; default: the shape's, uniform.
    inertia: Option<[f64; 6]>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GraspsFile {
    count: usize,
    /// The box's shorthand: grasps along the top edge from y_first to y_last, depth below the top.
    y_first: Option<f64>,
    y_last: Option<f64>,
    depth: Option<f64>,
    /// Any shape: the first and last grasp points in the object frame.
    first: Option<[f64; 3]>,
    last: Option<[f64; 3]>,
    rpy: [f64; 3],
    pregrasp_height: f64,
}

/// Computed-torque controller gains (`[controller]`), used by the simulation.
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSettings {
    /// Position gain (1/s²); default 400.
    pub kp: f64,
    /// Velocity gain (1/s); default 40.
    pub kd: f64,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        ControllerSettings { kp: 400.0, kd: 40.0 }
    }
}

/// A validated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Where it came from (a path or `<embedded scenes/paper.toml>`), for messages.
    pub source: String,
    /// The file's text as read.
    pub source_text: String,
    /// Directory relative paths in the file are resolved against; `None` for the embedded default.
    pub dir: Option<PathBuf>,
    /// One line about the scene.
    pub description: String,
    /// The URDF path as written (relative to the scene's directory).
    pub urdf: String,
    /// A label for the arm (Baxter: `left` or `right`), if given; it names the
    /// recordings' layout when it says more than the URDF's robot name.
    pub arm: Option<String>,
    /// The chain's base link (`None`: the URDF's root link).
    pub base_frame: Option<String>,
    /// The URDF frame the tool is fixed to: the chain's tip.
    pub tool_frame: String,
    /// The tool (grasp) frame in `tool_frame` (`[robot] tool_offset`; `None`:
    /// the tool frame is `tool_frame` itself).
    pub tool_offset: Option<Pose>,
    /// `[robot] mesh_path`: folders where the recordings look for the URDF's
    /// visual meshes, as written (relative to the scene's directory).
    pub mesh_path: Vec<String>,
    /// Gravity on.
    pub gravity: bool,
    /// Start joint angles by joint name, as written.
    pub start: Vec<(String, f64)>,
    /// The table.
    pub table: Table,
    /// The object.
    pub object: ObjectSpec,
    /// The scene's grasps (the paper's 10).
    pub grasps: Vec<Grasp>,
    /// Distance of the pre-grasp from the grasp along the approach (m).
    pub pregrasp_height: f64,
    /// `[ik]`.
    pub ik: IkSettings,
    /// `[controller]`.
    pub controller: ControllerSettings,
    /// `[timing]`.
    pub timing: Timing,
    /// `[gripper]` (Baxter's values as a placeholder when the scene has none:
    /// see [`Scene::has_gripper`] and [`Scene::require_gripper`]).
    pub gripper: crate::planning::Gripper,
    /// Whether the scene has a `[gripper]` table.
    pub has_gripper: bool,
    /// `[grasp_space]`.
    pub grasp_space: crate::planning::GraspSpace,
    /// `[safety]`.
    pub safety: Safety,
    /// `[checks]`: regression gates for `--check` (none by default).
    pub checks: crate::planning::checks::ChecksSpec,
}

impl Scene {
    /// Read and validate a scene file (relative paths resolve against its directory).
    pub fn from_file(path: &Path) -> Result<Scene, Error> {
        Scene::from_file_with(path, &Limits::default())
    }

    /// Parse and validate scene text; `dir` resolves the URDF path (`None`: embedded).
    pub fn from_toml(text: &str, source: &str, dir: Option<PathBuf>) -> Result<Scene, Error> {
        Scene::from_toml_with(text, source, dir, &Limits::default())
    }

    /// [`Scene::from_file`] with `limits` on the sizes the scene controls.
    pub fn from_file_with(path: &Path, limits: &Limits) -> Result<Scene, Error> {
        let text = crate::input::read_text_bounded(path, crate::input::MAX_TEXT_FILE_BYTES, false)
            .map_err(|error| Error::Io { path: path.to_path_buf(), error })?;
        let dir = path.parent().map(|p| if p.as_os_str().is_empty() { PathBuf::from(".") } else { p.to_path_buf() });
        Scene::from_toml_with(&text, &path.display().to_string(), dir, limits)
    }

    /// [`Scene::from_toml`] with `limits` on the sizes the scene controls
    /// (`[grasps] count`, the IK's iteration budget and substeps).
    pub fn from_toml_with(text: &str, source: &str, dir: Option<PathBuf>, limits: &Limits) -> Result<Scene, Error> {
        let f: SceneFile = parse_toml(text, source)?;
        let robot = robot(&f.robot, source)?;
        let table = table(&f.table, source)?;
        let object = object(&f.object, &table, source, dir.as_deref(), limits)?;
        let grasps = grasps(&f.grasps, &object, limits, source)?;
        settings(&f, limits, source)?;
        f.checks.validate(source).map_err(|e| Error::InvalidField {
            path: source.to_string(),
            field: "checks".into(),
            reason: e.0.trim_start_matches(&format!("{source}: ")).to_string(),
        })?;
        Ok(Scene {
            source: source.to_string(),
            source_text: text.to_string(),
            dir,
            description: f.description,
            urdf: f.robot.urdf,
            arm: f.robot.arm,
            base_frame: f.robot.base_frame,
            tool_frame: robot.tool_frame,
            tool_offset: robot.tool_offset,
            mesh_path: f.robot.mesh_path,
            gravity: f.robot.gravity,
            start: robot.start,
            table,
            object,
            grasps,
            pregrasp_height: f.grasps.pregrasp_height,
            ik: f.ik,
            controller: f.controller,
            timing: f.timing,
            has_gripper: f.gripper.is_some(),
            gripper: f.gripper.unwrap_or_default(),
            grasp_space: f.grasp_space,
            safety: f.safety,
            checks: f.checks,
        })
    }

    /// `Ok` when the scene has a `[gripper]`; else an error naming the missing
    /// table and what needs it (`needed_by`, for example "pareto's gripper checks").
    pub fn require_gripper(&self, needed_by: &str) -> Result<(), Error> {
        if self.has_gripper {
            return Ok(());
        }
        Err(field_err(
            &self.source,
            "gripper",
            format!(
                "missing: {needed_by} needs the robot's hand (max_opening, min_opening, finger, finger_tip, palm, palm_center; \
                 docs/formats.md); no hand is assumed (Baxter's is in scenes/paper.toml)"
            ),
        ))
    }

    /// The dense candidate set of `[grasp_space]` on this scene's object.
    #[must_use]
    pub fn dense_grasps(&self) -> Vec<Grasp> {
        self.dense_grasps_until(|| false).unwrap_or_default()
    }

    /// [`Scene::dense_grasps`], stopped (`None`) when `stop` says so: the
    /// face grid on a box, antipodal chords on any other solid
    /// ([`crate::planning::GraspSpace::antipodal_until`]; friction cones of
    /// `[gripper] friction`, else [`crate::planning::DEFAULT_CONE_FRICTION`]).
    #[must_use]
    pub fn dense_grasps_until(&self, stop: fn() -> bool) -> Option<Vec<Grasp>> {
        let (finger, pre) = (self.gripper.finger[0], self.pregrasp_height);
        if self.object.is_box() {
            return self.grasp_space.candidates_until(&self.object.size, finger, pre, stop);
        }
        let query = crate::engine::solid::SolidQuery::rays_only(&self.object.solid);
        let mu = self.gripper.friction.unwrap_or(crate::planning::candidates::DEFAULT_CONE_FRICTION);
        self.grasp_space.antipodal_until(&query, self.object.solid.bounding_box(), finger, mu, pre, stop)
    }

    /// Path of the URDF, resolved against the scene's directory (`None`: the embedded default).
    #[must_use]
    pub fn urdf_path(&self) -> Option<PathBuf> {
        self.dir.as_ref().map(|d| d.join(&self.urdf))
    }

    /// `[robot] mesh_path` resolved against the scene's directory.
    #[must_use]
    pub fn mesh_dirs(&self) -> Vec<PathBuf> {
        self.mesh_path.iter().map(|m| self.dir.as_ref().map_or_else(|| PathBuf::from(m), |d| d.join(m))).collect()
    }
}

/// `[robot]`: the tool frame and the start angles.
struct RobotSpec {
    tool_frame: String,
    tool_offset: Option<Pose>,
    start: Vec<(String, f64)>,
}

/// The largest `[robot] tool_offset` distance along any axis (m): no hand reaches further.
const MAX_TOOL_OFFSET: f64 = 2.0;

fn robot(r: &RobotFile, source: &str) -> Result<RobotSpec, Error> {
    let bad = |field: &str, reason: String| field_err(source, field, reason);
    let tool_frame = match (&r.tool_frame, r.arm.as_deref()) {
        (Some(t), _) => t.clone(),
        (None, Some(arm @ ("left" | "right"))) => format!("{arm}_gripper"),
        (None, _) => return Err(bad(
            "robot.tool_frame",
            "missing: name the chain's tip frame, the tool frame the grasps are given in (e.g. panda_hand_tcp, tool0)"
                .into(),
        )),
    };
    let mut start = Vec::new();
    for (name, value) in &r.start {
        let x = value.as_float().or_else(|| value.as_integer().map(|i| i as f64));
        let x =
            x.ok_or_else(|| bad(&format!("robot.start.{name}"), format!("must be a number (rad or m), got {value}")))?;
        check_finite(source, &format!("robot.start.{name}"), &[x])?;
        start.push((name.clone(), x));
    }
    let tool_offset = match &r.tool_offset {
        Some(o) => {
            check_finite(source, "robot.tool_offset.xyz", &o.xyz)?;
            check_finite(source, "robot.tool_offset.rpy", &o.rpy)?;
            if o.xyz.iter().any(|x| x.abs() > MAX_TOOL_OFFSET) {
                return Err(bad(
                    "robot.tool_offset.xyz",
                    format!("{:?} m: a tool more than {MAX_TOOL_OFFSET} m from its flange", o.xyz),
                ));
            }
            Some(pose_from_xyz_rpy(o.xyz, o.rpy))
        }
        None => None,
    };
    Ok(RobotSpec { tool_frame, tool_offset, start })
}

fn table(t: &TableFile, source: &str) -> Result<Table, Error> {
    check_finite(source, "table.size", &t.size)?;
    check_finite(source, "table.position", &t.position)?;
    if t.size.iter().any(|&x| x <= 0.0) {
        return Err(field_err(source, "table.size", format!("sizes must be positive (m), got {:?}", t.size)));
    }
    Ok(Table { size: Vector3::from(t.size), position: Vector3::from(t.position) })
}

fn object(
    o: &ObjectFile,
    table: &Table,
    source: &str,
    dir: Option<&Path>,
    limits: &Limits,
) -> Result<ObjectSpec, Error> {
    let bad = |field: &str, reason: String| field_err(source, field, reason);
    check_finite(source, "object.position", &o.position)?;
    check_finite(source, "object.rpy", &o.rpy)?;
    use crate::model::urdf::{MAX_LENGTH, MAX_MASS};
    let length = |field: &str, x: Option<f64>, shape: &str| -> Result<f64, Error> {
        let x = x.ok_or_else(|| bad(field, format!("missing field: a {shape} needs it")))?;
        check_finite(source, field, &[x])?;
        if x <= 0.0 || x > MAX_LENGTH {
            return Err(bad(field, format!("must be positive (m) and at most {MAX_LENGTH:e}, got {x:?}")));
        }
        Ok(x)
    };
    let shape = o.shape.as_deref().unwrap_or("box");
    let unused = |fields: &[(&str, bool)]| -> Result<(), Error> {
        match fields.iter().find(|(_, given)| *given) {
            Some((f, _)) => Err(bad(&format!("object.{f}"), format!("not a field of a {shape} object"))),
            None => Ok(()),
        }
    };
    let solid = match shape {
        "box" => {
            unused(&[
                ("radius", o.radius.is_some()),
                ("length", o.length.is_some()),
                ("mesh", o.mesh.is_some()),
                ("scale", o.scale.is_some()),
            ])?;
            let size = o.size.ok_or_else(|| bad("object.size", "missing field: a box needs it".into()))?;
            check_finite(source, "object.size", &size)?;
            if size.iter().any(|&x| x <= 0.0 || x > MAX_LENGTH) {
                return Err(bad(
                    "object.size",
                    format!("sizes must be positive (m) and at most {MAX_LENGTH:e}, got {size:?}"),
                ));
            }
            Solid::Box { size: Vector3::from(size) }
        }
        "cylinder" => {
            unused(&[("size", o.size.is_some()), ("mesh", o.mesh.is_some()), ("scale", o.scale.is_some())])?;
            Solid::Cylinder {
                radius: length("object.radius", o.radius, "cylinder")?,
                length: length("object.length", o.length, "cylinder")?,
            }
        }
        "sphere" => {
            unused(&[
                ("size", o.size.is_some()),
                ("length", o.length.is_some()),
                ("mesh", o.mesh.is_some()),
                ("scale", o.scale.is_some()),
            ])?;
            Solid::Sphere { radius: length("object.radius", o.radius, "sphere")? }
        }
        "mesh" => {
            unused(&[("size", o.size.is_some()), ("radius", o.radius.is_some()), ("length", o.length.is_some())])?;
            let file = o
                .mesh
                .as_ref()
                .ok_or_else(|| bad("object.mesh", "missing field: a mesh object needs its file".into()))?;
            let path = match dir {
                Some(d) if file.is_relative() => d.join(file),
                _ => file.clone(),
            };
            let max = if limits.allow_large { usize::MAX } else { crate::model::MAX_TRIANGLES };
            let mesh = crate::model::TriMesh::from_file(&path, o.scale.unwrap_or(1.0), max)?;
            if mesh.extent() > MAX_LENGTH {
                return Err(bad(
                    "object.mesh",
                    format!("{}: {:e} m across, more than {MAX_LENGTH:e}", path.display(), mesh.extent()),
                ));
            }
            let crossing = crate::engine::solid::crossing_triangles(&mesh, crate::engine::solid::CROSSING_BUDGET);
            match crossing {
                Ok(Some((a, b))) => {
                    return Err(bad(
                        "object.mesh",
                        format!("{}: triangles {} and {} cross each other: the surface runs through itself", path.display(), a + 1, b + 1),
                    ))
                }
                Ok(None) => {}
                Err(n) => eprintln!(
                    "postgrasp: warning: {}: not tested for a surface that runs through itself beyond {n} pairs of triangles",
                    path.display()
                ),
            }
            Solid::Mesh(mesh)
        }
        other => return Err(bad("object.shape", format!("'{other}' is not a shape: box, cylinder, sphere or mesh"))),
    };
    let volume = (!matches!(solid, Solid::Box { .. })).then(|| crate::engine::solid::volume_properties(&solid));
    let mass = match (o.mass, o.density) {
        (Some(m), None) => {
            check_finite(source, "object.mass", &[m])?;
            m
        }
        (None, Some(d)) => {
            check_finite(source, "object.density", &[d])?;
            if d <= 0.0 {
                return Err(bad("object.density", format!("must be positive (kg/m³), got {d:?}")));
            }
            let v = volume.map_or_else(
                || match &solid {
                    Solid::Box { size } => size.x * size.y * size.z,
                    _ => 0.0,
                },
                |v| v.volume,
            );
            d * v
        }
        (Some(_), Some(_)) => return Err(bad("object.density", "give mass or density, not both".into())),
        (None, None) => return Err(bad("object.mass", "missing field: give mass (kg) or density (kg/m³)".into())),
    };
    if mass <= 0.0 || mass > MAX_MASS {
        return Err(bad("object.mass", format!("must be positive (kg) and at most {MAX_MASS:e}, got {mass:?}")));
    }
    let (size, _) = solid.bounding_box();
    let com = volume.map_or_else(Vector3::zeros, |v| v.com);
    let inertia_com = match o.inertia {
        Some(i) => {
            check_finite(source, "object.inertia", &i)?;
            let m = Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]);
            crate::model::urdf::check_inertia(&m).map_err(|r| bad("object.inertia", r))?;
            m
        }
        None => match &volume {
            Some(v) => v.inertia_com(mass),
            None => SpatialInertia::uniform_box(mass, size).inertia_com(),
        },
    };
    let base_from_object = pose_from_xyz_rpy(o.position, o.rpy);
    let object = ObjectSpec { solid, size, com, mass, inertia_com, base_from_object };
    let lowest = object.lowest_point();
    if (lowest - table.top()).abs() > 1e-6 {
        return Err(bad(
            "object.position",
            format!(
                "the object's bottom is at z = {lowest:.6} m but the table top is at z = {:.6} m: it must stand on the table",
                table.top()
            ),
        ));
    }
    // The CoM over the object's own support, else it would topple.
    let com_in_base = base_from_object * nalgebra::Point3::from(object.com);
    let outside = object.solid.com_outside_support(&base_from_object, &com_in_base, 1e-6);
    if outside > 1e-6 {
        return Err(bad(
            "object.position",
            format!(
                "the object's centre of mass ({:.6}, {:.6}) m is {outside:.6} m beside the part of the {} that touches the table: it would topple (turn it with rpy)",
                com_in_base.x,
                com_in_base.y,
                object.solid.kind()
            ),
        ));
    }
    // The CoM above the table's top, else the object would fall off its edge.
    let com = com_in_base.coords;
    let off = |c: f64, centre: f64, size: f64| ((c - centre).abs() - size / 2.0).max(0.0);
    let (dx, dy) = (off(com.x, table.position.x, table.size.x), off(com.y, table.position.y, table.size.y));
    if dx > 0.0 || dy > 0.0 {
        return Err(bad(
            "object.position",
            format!(
                "the object's centre ({:.6}, {:.6}) m is {:.6} m beyond the table's edge (its top spans x {:.6}..{:.6}, y {:.6}..{:.6} m): it must stand on the table",
                com.x,
                com.y,
                dx.hypot(dy),
                table.position.x - table.size.x / 2.0,
                table.position.x + table.size.x / 2.0,
                table.position.y - table.size.y / 2.0,
                table.position.y + table.size.y / 2.0
            ),
        ));
    }
    Ok(object)
}

/// `[grasps]`: `count` grasps evenly along the object's top edge (object y).
fn grasps(g: &GraspsFile, object: &ObjectSpec, limits: &Limits, source: &str) -> Result<Vec<Grasp>, Error> {
    let bad = |field: &str, reason: String| field_err(source, field, reason);
    let size = object.size;
    check_finite(source, "grasps", &[g.pregrasp_height])?;
    check_finite(source, "grasps.rpy", &g.rpy)?;
    if g.count == 0 {
        return Err(bad("grasps.count", "must be at least 1".into()));
    }
    limits.check("grasps.count", "grasps", g.count as f64, limits.candidates).map_err(|r| bad("grasps.count", r))?;
    let (first, last) = match (g.y_first, g.y_last, g.depth, g.first, g.last) {
        (Some(y_first), Some(y_last), Some(depth), None, None) => {
            check_finite(source, "grasps", &[y_first, y_last, depth])?;
            if !object.is_box() {
                return Err(bad(
                    "grasps.y_first",
                    format!("y_first, y_last and depth are a box's top edge; this object is a {}: give first and last (points in the object frame)", object.solid.kind()),
                ));
            }
            for (field, y) in [("grasps.y_first", y_first), ("grasps.y_last", y_last)] {
                if y.abs() > size.y / 2.0 {
                    return Err(bad(field, format!("grasp at y = {y} m is outside the object (|y| <= {} m)", size.y / 2.0)));
                }
            }
            if !(0.0..=size.z).contains(&depth) {
                return Err(bad("grasps.depth", format!("{depth} m is outside the object's height 0..{} m", size.z)));
            }
            ([0.0, y_first, size.z / 2.0 - depth], [0.0, y_last, size.z / 2.0 - depth])
        }
        (None, None, None, Some(first), Some(last)) => {
            let (extent, centre) = object.solid.bounding_box();
            for (field, p) in [("grasps.first", first), ("grasps.last", last)] {
                check_finite(source, field, &p)?;
                let off = Vector3::from(p) - centre;
                if (0..3).any(|k| off[k].abs() > extent[k] / 2.0 + 1e-9) {
                    return Err(bad(
                        field,
                        format!("{p:?} m is outside the object's bounding box (centre {:?} m, extent {:?} m)", centre.as_slice(), extent.as_slice()),
                    ));
                }
            }
            (first, last)
        }
        _ => {
            return Err(bad(
                "grasps",
                "give the grasp line either as y_first, y_last and depth (a box's top edge) or as first and last (points in the object frame)".into(),
            ))
        }
    };
    if g.pregrasp_height <= 0.0 {
        return Err(bad("grasps.pregrasp_height", format!("must be positive (m), got {:?}", g.pregrasp_height)));
    }
    Ok((0..g.count)
        .map(|k| {
            let p: [f64; 3] = std::array::from_fn(|i| {
                if g.count == 1 {
                    first[i]
                } else {
                    first[i] + (last[i] - first[i]) * k as f64 / (g.count - 1) as f64
                }
            });
            let object_from_grasp = Translation3::new(p[0], p[1], p[2]) * pose_from_xyz_rpy([0.0; 3], g.rpy);
            Grasp::new(k + 1, format!("paper {}", k + 1), object_from_grasp, g.pregrasp_height)
        })
        .collect())
}

/// `[ik]`, `[controller]`, `[timing]`, `[gripper]`, `[grasp_space]`.
fn settings(f: &SceneFile, limits: &Limits, source: &str) -> Result<(), Error> {
    let bad = |field: &str, reason: String| field_err(source, field, reason);
    if f.ik.max_iterations == 0 || f.ik.substeps == 0 {
        return Err(bad("ik", "max_iterations and substeps must be at least 1".into()));
    }
    let budget = f.ik.max_iterations as f64 * (1.0 + f.ik.restarts as f64);
    limits
        .check("ik.max_iterations x (1 + ik.restarts)", "IK iterations per pose", budget, limits.ik_iterations)
        .map_err(|r| bad("ik.max_iterations x (1 + ik.restarts)", r))?;
    limits
        .check("ik.substeps", "RK4 substeps per waypoint", f.ik.substeps as f64, limits.substeps)
        .map_err(|r| bad("ik.substeps", r))?;
    check_finite(source, "ik.null_space_gain", &[f.ik.null_space_gain])?;
    check_finite(source, "controller", &[f.controller.kp, f.controller.kd])?;
    if f.controller.kp <= 0.0 || f.controller.kd <= 0.0 {
        return Err(bad(
            "controller",
            format!("kp and kd must be positive, got {:?} and {:?}", f.controller.kp, f.controller.kd),
        ));
    }
    let t = &f.timing;
    check_finite(source, "timing", &[t.approach, t.descend, t.hold, t.retreat])?;
    if t.approach <= 0.0 || t.descend <= 0.0 || t.retreat <= 0.0 || t.hold < 0.0 {
        return Err(bad("timing", format!("durations must be positive (hold may be 0), got {t:?}")));
    }
    if let Some(g) = &f.gripper {
        g.validate().map_err(|(field, r)| bad(field, r))?;
    }
    f.grasp_space.validate().map_err(|(field, r)| bad(field, r))?;
    f.safety.validate().map_err(|(field, r)| bad(field, r))?;
    Ok(())
}
