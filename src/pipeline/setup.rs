//! The loaded robot and scene every run shares ([`Setup`]), and the inputs of
//! a sweep ([`Inputs`]: setup, tasks, grasps), validated before anything runs.

use std::path::{Path, PathBuf};

use nalgebra::{Rotation3, Vector3};

use crate::error::{BadInput, Error};
use crate::metrics::grip::corner_radius;
use crate::metrics::{GripProblem, PadContact};
use crate::model::{gravity_if, Chain, ChainOptions, Payload, RobotTree};
use crate::planning::candidates::{load_candidate_file, pick};
use crate::planning::variation::Variant;
use crate::planning::{
    defaults, field_err, file_safe, Grasp, GraspModel, GraspSelection, GraspSource, Limits, Scene, Task,
};
use crate::spatial::Pose;

/// The name of the tool frame that `[robot] tool_offset` places beyond the URDF's `tool_frame`.
pub const TOOL_OFFSET_FRAME: &str = "tcp";

/// The loaded robot and scene every run of a sweep shares.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The validated scene.
    pub scene: Scene,
    /// The robot's whole URDF tree (recordings draw every link).
    pub tree: RobotTree,
    /// The arm without payload, gravity as configured.
    pub chain: Chain,
    /// Index of the tool (grasp) frame in `chain`.
    pub frame: usize,
    /// Its name: the scene's `tool_frame`, or `TOOL_OFFSET_FRAME` with a `tool_offset`.
    pub tool_name: String,
    /// The moving body that carries the tool frame (the tool frame is never fixed to the base).
    pub tool_body: usize,
    /// The start posture, one angle per coordinate of `chain`.
    pub q_start: Vec<f64>,
    /// The URDF as named and the digest of its text (a shard's input digests include it).
    pub urdf_digest: (String, u64),
    /// Ray queries on the object, built on first use ([`Setup::pad_patch`] on a non-box solid).
    object_rays: std::sync::OnceLock<std::sync::Arc<crate::engine::solid::SolidQuery>>,
}

impl Setup {
    /// Load the scene's robot; `gravity` overrides the scene's setting.
    pub fn new(scene: Scene, gravity: Option<bool>) -> Result<Setup, Error> {
        let (tree, urdf_digest) = match scene.urdf_path() {
            Some(p) => {
                let text = crate::input::read_text_bounded(&p, crate::input::MAX_TEXT_FILE_BYTES, false)
                    .map_err(|error| Error::Io { path: p.clone(), error })?;
                let name = p.display().to_string();
                (RobotTree::from_urdf_str(&text, &name)?, (name, crate::input::digest(text.as_bytes())))
            }
            None => (
                RobotTree::from_urdf_str(defaults::BAXTER_URDF, defaults::BAXTER_URDF_SOURCE)?,
                (defaults::BAXTER_URDF_SOURCE.to_string(), crate::input::digest(defaults::BAXTER_URDF.as_bytes())),
            ),
        };
        let gravity = gravity.unwrap_or(scene.gravity);
        let base = scene.base_frame.clone().unwrap_or_else(|| tree.links[tree.root].name.clone());
        let mut chain =
            Chain::new(&tree, &base, &scene.tool_frame, &ChainOptions::default())?.with_gravity(gravity_if(gravity));
        chain.print_warnings();
        let tool_name = match &scene.tool_offset {
            Some(offset) => {
                chain = chain.with_frame(TOOL_OFFSET_FRAME, &scene.tool_frame, *offset).map_err(|_| {
                    field_err(
                        &scene.source,
                        "robot.tool_offset",
                        format!("the URDF has a link named '{TOOL_OFFSET_FRAME}', the name of the offset tool frame: give it as tool_frame without an offset"),
                    )
                })?;
                TOOL_OFFSET_FRAME.to_string()
            }
            None => scene.tool_frame.clone(),
        };
        let frame = chain.frame_id(&tool_name)?;
        let Some(tool_body) = chain.frames[frame].body else {
            return Err(field_err(
                &scene.source,
                "robot.tool_frame",
                format!("'{}' is fixed to the base: no joint of the arm moves it", scene.tool_frame),
            ));
        };
        if let Some(hand) = scene.gripper.hand_payload(&tool_name) {
            chain = chain.with_load(&hand).map_err(|e| field_err(&scene.source, "gripper.mass", e.to_string()))?;
        }
        let q_start = start_posture(&scene, &chain)?;
        Ok(Setup {
            scene,
            tree,
            chain,
            frame,
            tool_name,
            tool_body,
            q_start,
            urdf_digest,
            object_rays: Default::default(),
        })
    }

    /// Whether gravity is on (the scene's setting or its override): read from
    /// the chain, the one place it is kept.
    #[must_use]
    pub fn gravity(&self) -> bool {
        self.chain.gravity != Vector3::zeros()
    }

    /// The object as a payload of the tool frame, its frame at `tool_from_object`.
    #[must_use]
    pub fn payload(&self, tool_from_object: Pose) -> Payload {
        let o = &self.scene.object;
        // The box's, cylinder's and sphere's frame is their CoM; a mesh's need not be.
        let frame_from_com =
            if o.com == Vector3::zeros() { tool_from_object } else { tool_from_object * o.object_from_com() };
        Payload { frame: self.tool_name.clone(), frame_from_com, mass: o.mass, inertia_com: o.inertia_com }
    }

    /// Where the pads touch the object at `grasp`: on a box the overlap of the
    /// pads with its faces (closed form), on any other solid the contact found
    /// on its real geometry ([`crate::planning::Gripper::patch_on`]: a line
    /// along a cylinder, a point on a sphere, a facet of a mesh).
    #[must_use]
    pub fn pad_patch(&self, grasp: &Grasp) -> Option<crate::planning::PadPatch> {
        let o = &self.scene.object;
        if o.is_box() {
            self.scene.gripper.patch(grasp, &o.size)
        } else {
            self.scene.gripper.patch_on(grasp, self.object_rays())
        }
    }

    /// Ray queries on the object's solid, built once (a variant's clone shares them).
    fn object_rays(&self) -> &crate::engine::solid::SolidQuery {
        self.object_rays.get_or_init(|| crate::engine::solid::SolidQuery::rays_only(&self.scene.object.solid).into())
    }

    /// The grip objective's model of `grasp`: `None` when the scene's gripper has
    /// no squeeze force or friction, or the pads would not touch the object. The
    /// torsion radius is that of rapier's contact points on the pad-object
    /// patch ([`Setup::pad_patch`]): the half-diagonal of its rectangle
    /// ([`crate::metrics::grip::corner_radius`]; half a line contact's length).
    #[must_use]
    pub fn grip_model(&self, grasp: &Grasp) -> Option<GripProblem> {
        let (available, friction) = self.scene.gripper.grip()?;
        let o = &self.scene.object;
        let patch = self.pad_patch(grasp)?;
        Some(GripProblem {
            contact: PadContact {
                friction,
                torsion_radius: corner_radius(patch.side_x, patch.side_z),
                width: patch.width,
                centre: patch.centre,
            },
            mass: o.mass,
            inertia_com: o.inertia_com,
            object_from_grasp: grasp.object_from_grasp,
            gravity: self.chain.gravity,
            available,
        })
    }

    /// The arm carrying the object as grasped by `grasp`.
    pub fn loaded_chain(&self, grasp: &Grasp) -> Result<Chain, Error> {
        self.chain.with_payload(&self.payload(grasp.object_from_grasp.inverse()))
    }
}

/// The scene's start angles in the chain's joint order: every joint named once,
/// each within its limits, no name that is not a joint of the chain.
fn start_posture(scene: &Scene, chain: &Chain) -> Result<Vec<f64>, Error> {
    let mut q = Vec::with_capacity(chain.nv());
    for b in &chain.bodies {
        let Some((_, x)) = scene.start.iter().find(|(n, _)| n == &b.joint_name) else {
            return Err(field_err(
                &scene.source,
                "robot.start",
                format!("no start angle for joint '{}'", b.joint_name),
            ));
        };
        q.push(*x);
    }
    if let Some(i) = chain.first_violation(crate::model::LimitKind::Position, &q) {
        let b = &chain.bodies[i];
        return Err(field_err(
            &scene.source,
            &format!("robot.start.{}", b.joint_name),
            format!("{} rad is outside the joint's limits [{}, {}]", q[i], b.limit.lower, b.limit.upper),
        ));
    }
    if let Some((name, _)) = scene.start.iter().find(|(n, _)| !chain.bodies.iter().any(|b| &b.joint_name == n)) {
        return Err(field_err(&scene.source, &format!("robot.start.{name}"), "names no joint of the arm".to_string()));
    }
    Ok(q)
}

/// Which scene, tasks and grasps a command runs, as the user named them.
#[derive(Clone, Debug, Default)]
pub struct InputSpec {
    /// Scene file (`None`: the embedded paper scene).
    pub scene: Option<PathBuf>,
    /// Task files (empty: the embedded paper tasks).
    pub tasks: Vec<PathBuf>,
    /// The candidates: the scene's grasps, the dense set or a file, all or some.
    pub grasps: GraspSelection,
    /// Override of the scene's gravity setting.
    pub gravity: Option<bool>,
    /// Override of the scene's `[gripper] model`.
    pub grasp_model: Option<GraspModel>,
    /// Bounds on the sizes the inputs imply.
    pub limits: Limits,
}

/// The loaded inputs of a sweep.
#[derive(Clone, Debug)]
pub struct Inputs {
    /// Robot and scene.
    pub setup: Setup,
    /// The tasks, in the order given.
    pub tasks: Vec<Task>,
    /// The grasps selected, in the order given.
    pub grasps: Vec<Grasp>,
    /// The set they come from in reports: `scene`, `dense` or the candidate file.
    pub grasp_set: String,
    /// The bounds the inputs were checked against.
    pub limits: Limits,
    /// What recordings draw of the robot, read at the first [`Inputs::visuals`].
    visuals: std::sync::OnceLock<crate::model::RobotVisuals>,
}

impl Inputs {
    /// Inputs already loaded and checked.
    #[must_use]
    pub fn new(setup: Setup, tasks: Vec<Task>, grasps: Vec<Grasp>, grasp_set: String, limits: Limits) -> Inputs {
        Inputs { setup, tasks, grasps, grasp_set, limits, visuals: std::sync::OnceLock::new() }
    }

    /// What recordings draw of the robot: the URDF's visuals with their meshes
    /// looked for in `mesh_dirs` (`--mesh-path`), then the scene's
    /// `[robot] mesh_path`, then beside the URDF ([`crate::model::RobotVisuals`]).
    /// Read at the first call; a warning names the meshes not drawn, once.
    pub fn visuals(&self, mesh_dirs: &[PathBuf]) -> &crate::model::RobotVisuals {
        self.visuals.get_or_init(|| {
            let max = if self.limits.allow_large { usize::MAX } else { crate::model::MAX_TRIANGLES };
            let v = self.setup.visuals(mesh_dirs, max);
            if let Some(w) = v.warning() {
                eprintln!("postgrasp: warning: {}: {w}", self.setup.urdf_digest.0);
            }
            v
        })
    }

    /// Load and validate everything `spec` names: the scene, its robot, the
    /// tasks (names must differ: they name the output files) and the grasps.
    pub fn load(spec: &InputSpec) -> crate::error::StudyResult<Inputs> {
        let mut scene = match &spec.scene {
            Some(p) => Scene::from_file_with(p, &spec.limits)?,
            None => defaults::paper_scene()?,
        };
        if let Some(m) = spec.grasp_model {
            if m == GraspModel::Friction {
                scene.require_gripper("--grasp-model friction")?;
            }
            scene.gripper.model = m;
            scene.gripper.validate().map_err(|(field, reason)| {
                BadInput(format!("--grasp-model {}: {}: {field}: {reason}", m.name(), scene.source))
            })?;
        }
        let setup = Setup::new(scene, spec.gravity)?;
        let tasks = load_tasks(&spec.tasks)?;
        for t in &tasks {
            t.check_start(&setup.scene.object.base_from_object, &setup.scene.source)?;
        }
        check_waypoints(&setup.scene, &tasks, &spec.limits)?;
        let (grasps, grasp_set) = resolve_grasps(&setup.scene, &spec.grasps, &spec.limits)?;
        Ok(Inputs::new(setup, tasks, grasps, grasp_set, spec.limits))
    }

    /// Check the control steps a simulated run of each task implies at time step `dt`.
    pub fn check_simulation(&self, dt: f64) -> Result<(), BadInput> {
        let t = &self.setup.scene.timing;
        for task in &self.tasks {
            let total = t.total(task.duration());
            self.limits.check_input(
                &format!("{} with the timing of {}", task.source, self.setup.scene.source),
                &format!("control steps ({total} s of simulated time at dt = {dt} s)"),
                total / dt,
                self.limits.sim_steps,
            )?;
        }
        Ok(())
    }

    /// Whether the grasps are the scene's own (`[grasps]`, the paper's).
    #[must_use]
    pub fn scene_grasps(&self) -> bool {
        self.grasp_set == "scene"
    }

    /// The name of a run's files: `<task>_gNN` for the scene's grasps,
    /// `<task>_<label>` (made [`file_safe`]) for any other set.
    #[must_use]
    pub fn stem(&self, task: &str, grasp: &Grasp) -> String {
        if self.scene_grasps() {
            format!("{task}_g{:02}", grasp.number)
        } else {
            format!("{task}_{}", file_safe(&grasp.label))
        }
    }

    /// [`Inputs::stem`] of the grasp numbered `number` (a run's `grasp`).
    #[must_use]
    pub fn stem_of(&self, task: &str, number: usize) -> String {
        match self.grasps.iter().find(|g| g.number == number) {
            Some(g) => self.stem(task, g),
            None => format!("{task}_g{number:02}"),
        }
    }

    /// Every (task index, grasp index) pair, task-major: the order of every sweep's results.
    #[must_use]
    pub fn pairs(&self) -> Vec<(usize, usize)> {
        (0..self.tasks.len()).flat_map(|t| (0..self.grasps.len()).map(move |g| (t, g))).collect()
    }
}

/// The waypoints every task's path and the descent at its sample rate imply.
fn check_waypoints(scene: &Scene, tasks: &[Task], limits: &Limits) -> Result<(), BadInput> {
    for task in tasks {
        let rate = task.sample_rate;
        limits.check_input(
            &format!("{}: sample_rate", task.source),
            &format!("waypoints ({rate} Hz over {} s)", task.duration()),
            task.duration() * rate + 1.0,
            limits.waypoints,
        )?;
        limits.check_input(
            &format!("{}: timing.descend with the sample_rate of {}", scene.source, task.source),
            &format!("descent waypoints ({rate} Hz over {} s)", scene.timing.descend),
            scene.timing.descend * rate + 1.0,
            limits.waypoints,
        )?;
    }
    Ok(())
}

/// Read task files (empty: the embedded paper tasks); two tasks may not share a name.
pub fn load_tasks(paths: &[PathBuf]) -> crate::error::StudyResult<Vec<Task>> {
    let tasks: Vec<Task> = if paths.is_empty() {
        defaults::paper_tasks()?
    } else {
        paths.iter().map(|p| Task::from_file(p)).collect::<Result<_, _>>()?
    };
    let mut names: Vec<&str> = tasks.iter().map(|t| t.name.as_str()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(
            BadInput(format!("two tasks are named '{}': their outputs would overwrite each other", w[0])).into()
        );
    }
    Ok(tasks)
}

/// The grasps `selection` names and the set's name in reports (`scene`,
/// `dense` or the file); an error for an empty set, one beyond the limits, an
/// id that names no grasp, or two labels that make one file name.
pub fn resolve_grasps(
    scene: &Scene,
    selection: &GraspSelection,
    limits: &Limits,
) -> crate::error::StudyResult<(Vec<Grasp>, String)> {
    let (all, set, described): (std::borrow::Cow<[Grasp]>, String, String) = match &selection.source {
        GraspSource::Scene => (scene.grasps.as_slice().into(), "scene".into(), format!("the scene {}", scene.source)),
        GraspSource::Dense => {
            scene.require_gripper("--grasps dense (the candidates are inset by the fingers' width)")?;
            let n = scene.grasp_space.count(&scene.object.size, scene.gripper.finger[0]);
            let field = format!("{}: grasp_space.spacing", scene.source);
            limits.check_input(&field, "dense candidates", n, limits.candidates)?;
            let Some(grasps) = scene.dense_grasps_until(crate::pipeline::interrupt::requested) else {
                return Err(crate::error::Interrupted(format!(
                    "interrupted while making {n} dense candidates: nothing written"
                ))
                .into());
            };
            (grasps.into(), "dense".into(), format!("the dense set of {}", scene.source))
        }
        GraspSource::File(p) => {
            let grasps = load_candidate_file(p, scene.pregrasp_height, limits)?;
            let mut stems: std::collections::HashMap<String, &str> = std::collections::HashMap::new();
            for g in &grasps {
                if let Some(other) = stems.insert(file_safe(&g.label), &g.label) {
                    return Err(BadInput(format!(
                        "{}: ids '{other}' and '{}' make the same file name '{}': rename one",
                        p.display(),
                        g.label,
                        file_safe(&g.label)
                    ))
                    .into());
                }
            }
            (grasps.into(), p.display().to_string(), p.display().to_string())
        }
    };
    let grasps = match &selection.ids {
        None => all.into_owned(),
        Some(ids) => pick(&all, ids, &described).map_err(BadInput)?,
    };
    if grasps.is_empty() {
        return Err(BadInput("--grasps: the candidate set is empty (check [grasp_space] of the scene)".into()).into());
    }
    Ok((grasps, set))
}

impl Setup {
    /// The URDF links from the chain's base to the tool frame's link (indices
    /// into `tree.links`): the links a recording draws even without visuals.
    #[must_use]
    pub fn arm_links(&self) -> Vec<usize> {
        let base = self.tree.link_id(&self.chain.base_link);
        let mut out = Vec::new();
        let mut link = self.tree.link_id(&self.scene.tool_frame);
        while let Some(l) = link {
            out.push(l);
            if Some(l) == base || out.len() > self.tree.links.len() {
                break;
            }
            link = self.tree.parent_joint(l).map(|j| self.tree.joints[j].parent);
        }
        out.reverse();
        out
    }

    /// What recordings draw of the robot: the URDF's visuals with their meshes
    /// (at most `max_triangles` each) looked for in `mesh_dirs`, then the
    /// scene's `[robot] mesh_path`, then beside the URDF ([`crate::model::RobotVisuals`]).
    #[must_use]
    pub fn visuals(&self, mesh_dirs: &[PathBuf], max_triangles: usize) -> crate::model::RobotVisuals {
        let mut dirs = mesh_dirs.to_vec();
        dirs.extend(self.scene.mesh_dirs());
        let urdf = self.scene.urdf_path();
        let urdf_dir = urdf.as_ref().and_then(|p| p.parent()).map(Path::to_path_buf);
        crate::model::RobotVisuals::load(&self.tree, urdf_dir.as_deref(), &dirs, &self.arm_links(), max_triangles)
    }

    /// This setup and `tasks` changed by `variant` (clones). Start offsets are clamped into the joint limits.
    #[must_use]
    pub fn varied(&self, variant: &Variant, tasks: &[Task]) -> (Setup, Vec<Task>) {
        let v = variant;
        // The variants keep the object's shape: built here, its ray queries are shared by every clone.
        if !self.scene.object.is_box() {
            self.object_rays();
        }
        let mut s = self.clone();
        let o = &mut s.scene.object;
        if let Some([dx, dy]) = v.position {
            o.base_from_object.translation.vector += Vector3::new(dx, dy, 0.0);
        }
        if let Some(deg) = v.yaw_deg {
            let r = Rotation3::from_axis_angle(&Vector3::z_axis(), deg.to_radians());
            o.base_from_object.rotation = r * o.base_from_object.rotation;
        }
        if let Some(k) = v.mass_factor {
            o.mass *= k;
            o.inertia_com *= k;
        }
        if let Some(offsets) = &v.start {
            for ((q, d), b) in s.q_start.iter_mut().zip(offsets).zip(&s.chain.bodies) {
                *q = (*q + d).clamp(b.limit.lower, b.limit.upper);
            }
        }
        if let Some(on) = v.gravity {
            s.chain = s.chain.clone().with_gravity(gravity_if(on));
        }
        if let Some(k) = v.null_space_gain_factor {
            s.scene.ik.null_space_gain *= k;
        }
        let tasks = tasks
            .iter()
            .map(|t| {
                let mut t = v.duration_factor.map_or_else(|| t.clone(), |k| t.time_scaled(k));
                // A path task has no segments: its time law is the file's.
                for seg in &mut t.segments {
                    if let Some(l) = v.time_law {
                        seg.time_law = l;
                    }
                }
                t
            })
            .collect();
        (s, tasks)
    }
}
