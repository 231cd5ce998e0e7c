//! The loaded robot and scene every run shares ([`Setup`]), and the inputs of
//! a sweep ([`Inputs`]: setup, tasks, grasps), validated before anything runs.

use std::path::PathBuf;

use nalgebra::Vector3;

use crate::error::{BadInput, Error};
use crate::metrics::grip::corner_radius;
use crate::metrics::{GripModel, PadContact};
use crate::model::{Chain, ChainOptions, Payload, RobotTree, STANDARD_GRAVITY};
use crate::planning::{defaults, field_err, Grasp, GraspModel, Limits, Scene, Task};
use crate::spatial::Pose;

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
    /// The start posture, one angle per coordinate of `chain`.
    pub q_start: Vec<f64>,
    /// Whether gravity is on (the scene's setting or its override).
    pub gravity: bool,
    /// The URDF as named and the digest of its text (a shard's input digests include it).
    pub urdf_digest: (String, u64),
}

impl Setup {
    /// Load the scene's robot; `gravity` overrides the scene's setting.
    pub fn new(scene: Scene, gravity: Option<bool>) -> Result<Setup, Error> {
        let (tree, urdf_digest) = match scene.urdf_path() {
            Some(p) => {
                let text = crate::input::read_text_bounded(&p, crate::input::MAX_TEXT_FILE_BYTES, false)
                    .map_err(|error| Error::Io { path: p.clone(), error })?;
                let name = p.display().to_string();
                (RobotTree::from_urdf_str(&text, &name)?, (name, super::shard::digest(text.as_bytes())))
            }
            None => (
                RobotTree::from_urdf_str(defaults::BAXTER_URDF, defaults::BAXTER_URDF_SOURCE)?,
                (defaults::BAXTER_URDF_SOURCE.to_string(), super::shard::digest(defaults::BAXTER_URDF.as_bytes())),
            ),
        };
        let gravity = gravity.unwrap_or(scene.gravity);
        let base = scene.base_frame.clone().unwrap_or_else(|| tree.links[tree.root].name.clone());
        let chain = Chain::new(&tree, &base, &scene.tool_frame, &ChainOptions::default())?.with_gravity(if gravity {
            STANDARD_GRAVITY
        } else {
            Vector3::zeros()
        });
        let frame = chain.frame_id(&scene.tool_frame)?;
        let q_start = start_posture(&scene, &chain)?;
        Ok(Setup { scene, tree, chain, frame, q_start, gravity, urdf_digest })
    }

    /// The object as a payload of the tool frame, its CoM at `tool_from_object`.
    #[must_use]
    pub fn payload(&self, tool_from_object: Pose) -> Payload {
        let o = &self.scene.object;
        Payload {
            frame: self.scene.tool_frame.clone(),
            frame_from_com: tool_from_object,
            mass: o.mass,
            inertia_com: o.inertia_com,
        }
    }

    /// The grip objective's model of `grasp`: `None` when the scene's gripper has
    /// no squeeze force or friction, or the pads would not touch the object. The
    /// torsion radius is that of rapier's four-corner contact on the pad-object
    /// overlap ([`crate::metrics::grip::corner_radius`]).
    #[must_use]
    pub fn grip_model(&self, grasp: &Grasp) -> Option<GripModel> {
        let (available, friction) = self.scene.gripper.grip()?;
        let o = &self.scene.object;
        let patch = self.scene.gripper.patch(grasp, &o.size)?;
        Some(GripModel {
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
    /// Grasp numbers of the scene (`None`: all).
    pub grasps: Option<Vec<usize>>,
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
    /// The scene's grasps selected, in the order given.
    pub grasps: Vec<Grasp>,
    /// The bounds the inputs were checked against.
    pub limits: Limits,
}

impl Inputs {
    /// Load and validate everything `spec` names: the scene, its robot, the
    /// tasks (names must differ: they name the output files) and the grasps.
    pub fn load(spec: &InputSpec) -> anyhow::Result<Inputs> {
        let mut scene = match &spec.scene {
            Some(p) => Scene::from_file_with(p, &spec.limits)?,
            None => defaults::paper_scene()?,
        };
        if let Some(m) = spec.grasp_model {
            scene.gripper.model = m;
            scene.gripper.validate().map_err(|(field, reason)| {
                BadInput(format!("--grasp-model {}: {}: {field}: {reason}", m.name(), scene.source))
            })?;
        }
        let setup = Setup::new(scene, spec.gravity)?;
        let tasks = load_tasks(&spec.tasks)?;
        check_waypoints(&setup.scene, &tasks, &spec.limits)?;
        let grasps = select_grasps(&setup.scene, spec.grasps.as_deref())?;
        Ok(Inputs { setup, tasks, grasps, limits: spec.limits })
    }

    /// Check the control steps a simulated run of each task implies at time step `dt`.
    pub fn check_simulation(&self, dt: f64) -> Result<(), BadInput> {
        let t = &self.setup.scene.timing;
        for task in &self.tasks {
            let total = t.approach + t.descend + 2.0 * t.hold + task.duration() + t.retreat;
            self.limits.check_input(
                &format!("{} with the timing of {}", task.source, self.setup.scene.source),
                &format!("control steps ({total} s of simulated time at dt = {dt} s)"),
                total / dt,
                self.limits.sim_steps,
            )?;
        }
        Ok(())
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
pub fn load_tasks(paths: &[PathBuf]) -> anyhow::Result<Vec<Task>> {
    let tasks: Vec<Task> = if paths.is_empty() {
        defaults::paper_tasks()?
    } else {
        paths.iter().map(|p| Task::from_file(p)).collect::<Result<_, _>>()?
    };
    let mut names: Vec<&str> = tasks.iter().map(|t| t.name.as_str()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        anyhow::bail!(BadInput(format!("two tasks are named '{}': their outputs would overwrite each other", w[0])));
    }
    Ok(tasks)
}

/// The scene's grasps with the given numbers (each once, in the order given), or all.
pub fn select_grasps(scene: &Scene, numbers: Option<&[usize]>) -> Result<Vec<Grasp>, BadInput> {
    let all = &scene.grasps;
    let Some(list) = numbers else { return Ok(all.clone()) };
    let mut out: Vec<Grasp> = Vec::new();
    for &n in list {
        let g = all.iter().find(|g| g.number == n).ok_or_else(|| {
            BadInput(format!(
                "there is no grasp {n}: the scene {} defines grasps 1..{} (grasps count from 1)",
                scene.source,
                all.len()
            ))
        })?;
        if !out.iter().any(|x| x.number == n) {
            out.push(g.clone());
        }
    }
    Ok(out)
}
