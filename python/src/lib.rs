//! postgrasp from Python: the library's pipeline in-process, NumPy in and out.
//!
//! Work runs on a Rust thread with the GIL released while the calling thread
//! polls Python's signal handlers every 50 ms: Ctrl-C in a notebook asks the
//! pipeline to stop (its cooperative flag) and raises `KeyboardInterrupt`;
//! the flag is cleared before the next call. Bad input raises `InputError` (a
//! `ValueError`) with the CLI's message.

use std::path::PathBuf;

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use postgrasp::error::Failure;
use postgrasp::kinematics::ik::Integrator;
use postgrasp::metrics::objective::{Norm, Objective};
use postgrasp::pipeline::outcomes;
use postgrasp::pipeline::resolve_grasps;
use postgrasp::pipeline::{evaluate_run_with, interrupt, Detail, Inputs, Setup};
use postgrasp::planning::{defaults, GraspSelection, Limits, Scene as RScene, Task as RTask};
use postgrasp::spatial::Pose;
use postgrasp::study::{self, Comparison, Console, Robustness, RunSet, Simulation, Study};
use rayon::prelude::*;

pyo3::create_exception!(
    _native,
    InputError,
    PyValueError,
    "Bad input: the file, field or value is named in the message."
);

/// Map a library or study error as the CLI does: interrupted → KeyboardInterrupt,
/// bad input → InputError, anything else → RuntimeError.
fn to_py(e: Failure) -> PyErr {
    let mut msg = e.to_string();
    let mut cause = std::error::Error::source(&e);
    while let Some(c) = cause {
        msg.push_str(&format!(": {c}"));
        cause = c.source();
    }
    match e.exit_code() {
        130 => PyKeyboardInterrupt::new_err("postgrasp: interrupted"),
        2 => InputError::new_err(msg),
        _ => PyRuntimeError::new_err(msg),
    }
}

/// Run `work` off the GIL on a scoped thread; poll Python's signals while it
/// runs. On a signal (KeyboardInterrupt), ask the pipeline to stop, wait for
/// the thread and raise. The stop flag is cleared before and after.
fn run_detached<T: Send>(py: Python<'_>, work: impl FnOnce() -> Result<T, Failure> + Send) -> PyResult<T> {
    interrupt::reset();
    let out = std::thread::scope(|s| {
        let (done, wait) = std::sync::mpsc::channel();
        let handle = s.spawn(move || {
            let r = work();
            let _ = done.send(());
            r
        });
        let wait = std::sync::Mutex::new(wait);
        let mut signal: Option<PyErr> = None;
        loop {
            // Wake at once when the work ends, else every 50 ms to look at Python's signals.
            let tick = py
                .detach(|| wait.lock().map(|w| w.recv_timeout(std::time::Duration::from_millis(50))).unwrap_or(Ok(())));
            if !matches!(tick, Err(std::sync::mpsc::RecvTimeoutError::Timeout)) {
                break;
            }
            if signal.is_none() {
                if let Err(e) = py.check_signals() {
                    interrupt::request();
                    signal = Some(e);
                }
            }
        }
        let joined = handle.join();
        match (signal, joined) {
            (Some(e), _) => Err(e),
            (None, Ok(r)) => r.map_err(to_py),
            (None, Err(_)) => Err(PyRuntimeError::new_err("postgrasp: internal error (a panic); please report it")),
        }
    });
    interrupt::reset();
    out
}

/// A scene: robot, table, object, grasps, gripper.
#[pyclass(module = "postgrasp._native")]
#[derive(Clone)]
struct Scene {
    inner: RScene,
    /// The file it was read from (None: the embedded paper scene).
    path: Option<PathBuf>,
    /// Whether a setter changed it since it was read (the file no longer says it).
    modified: bool,
    gravity: Option<bool>,
}

#[pymethods]
impl Scene {
    /// Read a scene file (TOML, as for `--scene`).
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Scene> {
        let inner = RScene::from_file(&path).map_err(|e| to_py(e.into()))?;
        Ok(Scene { inner, path: Some(path), modified: false, gravity: None })
    }

    /// The embedded paper scene (`scenes/paper.toml`: Baxter, the 0.4 kg cuboid, 10 grasps).
    #[staticmethod]
    fn paper() -> PyResult<Scene> {
        let inner = defaults::paper_scene().map_err(|e| to_py(e.into()))?;
        Ok(Scene { inner, path: None, modified: false, gravity: None })
    }

    /// Where it came from.
    #[getter]
    fn source(&self) -> String {
        self.inner.source.clone()
    }

    /// Its `description`.
    #[getter]
    fn description(&self) -> String {
        self.inner.description.clone()
    }

    /// The object's CoM in the base frame (m), shape (3,).
    #[getter]
    fn get_object_position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.object.base_from_object.translation.vector.as_slice().to_vec().into_pyarray(py)
    }

    #[setter]
    fn set_object_position(&mut self, xyz: [f64; 3]) -> PyResult<()> {
        if xyz.iter().any(|x| !x.is_finite()) {
            return Err(InputError::new_err(format!("object_position: {xyz:?} is not finite")));
        }
        self.inner.object.base_from_object.translation = Translation3::new(xyz[0], xyz[1], xyz[2]);
        self.modified = true;
        Ok(())
    }

    /// The object's mass (kg); setting it scales the inertia with it.
    #[getter]
    fn get_object_mass(&self) -> f64 {
        self.inner.object.mass
    }

    #[setter]
    fn set_object_mass(&mut self, mass: f64) -> PyResult<()> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(InputError::new_err(format!("object_mass: must be positive (kg), got {mass:?}")));
        }
        let k = mass / self.inner.object.mass;
        self.inner.object.mass = mass;
        self.inner.object.inertia_com *= k;
        self.modified = true;
        Ok(())
    }

    /// Gravity: None (the scene's `[robot] gravity`), True or False.
    #[getter]
    fn get_gravity(&self) -> Option<bool> {
        self.gravity
    }

    #[setter]
    fn set_gravity(&mut self, on: Option<bool>) {
        self.gravity = on;
    }

    /// The IK integrator: "rk4" (reference) or "taylor" (screening).
    #[getter]
    fn get_integrator(&self) -> String {
        match self.inner.ik.integrator {
            Integrator::Rk4 => "rk4".into(),
            Integrator::Taylor => "taylor".into(),
        }
    }

    #[setter]
    fn set_integrator(&mut self, name: &str) -> PyResult<()> {
        self.inner.ik.integrator = match name {
            "rk4" => Integrator::Rk4,
            "taylor" => Integrator::Taylor,
            _ => return Err(InputError::new_err(format!("integrator: '{name}' is not rk4 or taylor"))),
        };
        self.modified = true;
        Ok(())
    }

    /// The scene's own grasps as an (N, 7) array of tool poses in the object
    /// frame (`x, y, z, qx, qy, qz, qw`).
    fn grasp_poses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self.inner.grasps.iter().map(|g| pose7(&g.object_from_grasp).to_vec()).collect();
        let n = rows.len();
        numpy::ndarray::Array2::from_shape_vec((n, 7), rows.concat()).expect("n x 7").into_pyarray(py)
    }

    fn __repr__(&self) -> String {
        format!("Scene({:?})", self.inner.source)
    }
}

/// A task: the object's motion after the grasp.
#[pyclass(module = "postgrasp._native")]
#[derive(Clone)]
struct Task {
    inner: RTask,
    path: Option<PathBuf>,
}

#[pymethods]
impl Task {
    /// Read a task file (TOML, as for `--task`).
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Task> {
        let inner = RTask::from_file(&path).map_err(|e| to_py(e.into()))?;
        Ok(Task { inner, path: Some(path) })
    }

    /// The paper's task `n` (1, 2 or 3), embedded.
    #[staticmethod]
    fn paper(n: usize) -> PyResult<Task> {
        let tasks = defaults::paper_tasks().map_err(|e| to_py(e.into()))?;
        let inner = tasks
            .into_iter()
            .nth(n.wrapping_sub(1))
            .ok_or_else(|| InputError::new_err(format!("Task.paper: no paper task {n} (1, 2 or 3)")))?;
        Ok(Task { inner, path: None })
    }

    /// Its name (the file's stem).
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// The phases' names.
    #[getter]
    fn phases(&self) -> Vec<String> {
        self.inner.phases().into_iter().map(|p| p.name).collect()
    }

    fn __repr__(&self) -> String {
        format!("Task({:?})", self.inner.name)
    }
}

fn pose7(p: &Pose) -> [f64; 7] {
    let q = UnitQuaternion::from_rotation_matrix(&p.rotation);
    let t = p.translation.vector;
    [t.x, t.y, t.z, q.i, q.j, q.k, q.w]
}

/// Grasps from an (N, 7) array of tool poses in the object frame, labelled.
fn grasps_from_array(
    scene: &RScene,
    poses: &PyReadonlyArray2<'_, f64>,
    labels: Option<Vec<String>>,
) -> PyResult<Vec<postgrasp::planning::Grasp>> {
    let shape = poses.shape();
    if shape.len() != 2 || shape[1] != 7 {
        return Err(InputError::new_err(format!(
            "grasps: an (N, 7) array of x, y, z, qx, qy, qz, qw, got shape {shape:?}"
        )));
    }
    let a = poses.as_array();
    if let Some(l) = &labels {
        if l.len() != shape[0] {
            return Err(InputError::new_err(format!("labels: {} for {} grasps", l.len(), shape[0])));
        }
    }
    let mut out = Vec::with_capacity(shape[0]);
    for i in 0..shape[0] {
        let r: Vec<f64> = (0..7).map(|j| a[[i, j]]).collect();
        if let Some(x) = r.iter().find(|x| !x.is_finite()) {
            return Err(InputError::new_err(format!("grasps: row {i}: {x:?} is not finite")));
        }
        // A candidate file's rule for the quaternion.
        let q = postgrasp::planning::unit_quaternion([r[3], r[4], r[5], r[6]])
            .map_err(|e| InputError::new_err(format!("grasps: row {i}: {e}")))?;
        let pose = Pose::from_parts(Translation3::new(r[0], r[1], r[2]), q.to_rotation_matrix());
        let label = labels.as_ref().map_or_else(|| format!("g{}", i + 1), |l| l[i].clone());
        out.push(postgrasp::planning::Grasp::new(i + 1, label, pose, scene.pregrasp_height));
    }
    Ok(out)
}

/// The result of [`evaluate`]: per grasp, arrays in the grasps' order.
#[pyclass(module = "postgrasp._native")]
struct Evaluation {
    runs: Vec<postgrasp::pipeline::RunResult>,
    selection: postgrasp::metrics::objective::Selection,
    joints: Vec<String>,
}

fn column<'py>(
    py: Python<'py>,
    runs: &[postgrasp::pipeline::RunResult],
    f: impl Fn(&postgrasp::pipeline::RunMetrics) -> Option<f64>,
) -> Bound<'py, PyArray1<f64>> {
    runs.iter().map(|r| r.metrics.as_ref().and_then(&f).unwrap_or(f64::NAN)).collect::<Vec<_>>().into_pyarray(py)
}

#[pymethods]
impl Evaluation {
    /// Grasp labels.
    #[getter]
    fn labels(&self) -> Vec<String> {
        self.runs.iter().map(|r| r.label.clone()).collect()
    }
    /// Grasp numbers (1-based, the scene's or the array's order).
    #[getter]
    fn numbers(&self) -> Vec<usize> {
        self.runs.iter().map(|r| r.grasp).collect()
    }
    /// Status per grasp (`ok`, `ik_failed`, ...).
    #[getter]
    fn status(&self) -> Vec<String> {
        self.runs.iter().map(|r| r.status.label().to_string()).collect()
    }
    /// The status in words (the failure's reason).
    #[getter]
    fn detail(&self) -> Vec<String> {
        self.runs.iter().map(|r| r.status.describe()).collect()
    }
    /// `∫ a² ds`, NaN where the run failed.
    #[getter]
    fn h_tov<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.runs, |m| Some(m.h_tov))
    }
    /// `∫ τᵀτ ds` (N²·m²).
    #[getter]
    fn h_tme<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.runs, |m| Some(m.h_tme))
    }
    /// `∫ m_e ds` (kg).
    #[getter]
    fn h_tem<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.runs, |m| Some(m.h_tem))
    }
    /// The time the task would take at the permissible speeds of `[safety]` (s).
    #[getter]
    fn safe_time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.runs, |m| Some(m.safe_time))
    }
    /// Available over required squeeze force (NaN without a grip model).
    #[getter]
    fn grip_margin<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.runs, |m| m.grip_margin)
    }
    /// The grasp number with the largest H_TOV (None if no run succeeded).
    #[getter]
    fn best_tov(&self) -> Option<usize> {
        self.selection.best_tov
    }
    /// The grasp number with the smallest H_TME.
    #[getter]
    fn best_tme(&self) -> Option<usize> {
        self.selection.best_tme
    }
    /// The grasp number with the smallest H_TEM.
    #[getter]
    fn best_tem(&self) -> Option<usize> {
        self.selection.best_tem
    }
    /// The conflict verdict in words.
    #[getter]
    fn verdict(&self) -> String {
        self.selection.verdict.clone()
    }
    /// The joints' names (the columns of `waypoints(i)["q"]`).
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.joints.clone()
    }

    /// Grasp `i`'s (0-based) waypoints: `t`, `s` (N,), `q`, `v`, `a`, `tau`
    /// (N, n), `tov_a2`, `effort`, `effective_mass` (N,); empty where it failed.
    fn waypoints<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        let r = self
            .runs
            .get(i)
            .ok_or_else(|| InputError::new_err(format!("waypoints: no grasp {i} (0..{})", self.runs.len())))?;
        let w = &r.waypoints;
        let n = self.joints.len();
        let d = PyDict::new(py);
        let scalar = |f: &dyn Fn(&postgrasp::pipeline::WaypointRecord) -> f64| w.iter().map(f).collect::<Vec<f64>>();
        let matrix = |f: &dyn Fn(&postgrasp::pipeline::WaypointRecord) -> &Vec<f64>| {
            let flat: Vec<f64> = w.iter().flat_map(|x| f(x).iter().copied()).collect();
            numpy::ndarray::Array2::from_shape_vec((w.len(), n), flat).expect("waypoints x joints")
        };
        d.set_item("t", scalar(&|x| x.t).into_pyarray(py))?;
        d.set_item("s", scalar(&|x| x.s).into_pyarray(py))?;
        d.set_item("q", matrix(&|x| &x.q).into_pyarray(py))?;
        d.set_item("v", matrix(&|x| &x.v).into_pyarray(py))?;
        d.set_item("a", matrix(&|x| &x.a).into_pyarray(py))?;
        d.set_item("tau", matrix(&|x| &x.tau).into_pyarray(py))?;
        d.set_item("tov_a2", scalar(&|x| x.tov_a2).into_pyarray(py))?;
        d.set_item("effort", scalar(&|x| x.effort).into_pyarray(py))?;
        d.set_item("effective_mass", scalar(&|x| x.effective_mass).into_pyarray(py))?;
        d.set_item("phase", w.iter().map(|x| x.phase.clone()).collect::<Vec<_>>())?;
        Ok(d)
    }

    fn __len__(&self) -> usize {
        self.runs.len()
    }

    fn __repr__(&self) -> String {
        let ok = self.runs.iter().filter(|r| r.status.label() == "ok").count();
        format!("Evaluation({} grasps, {ok} ok; {})", self.runs.len(), self.selection.verdict)
    }
}

/// `grasps`: None (the scene's), a selection string (`"dense"`, `"paper:1,4"`,
/// a candidate file), or an (N, 7) array with optional labels.
fn pick_grasps(
    scene: &RScene,
    grasps: Option<&Bound<'_, PyAny>>,
    labels: Option<Vec<String>>,
) -> PyResult<(Vec<postgrasp::planning::Grasp>, String)> {
    let Some(g) = grasps else {
        return resolve_grasps(scene, &GraspSelection::scene(), &Limits::default()).map_err(to_py);
    };
    if let Ok(s) = g.extract::<String>() {
        let sel: GraspSelection = s.parse().map_err(|e: String| InputError::new_err(format!("grasps: {e}")))?;
        return resolve_grasps(scene, &sel, &Limits::default()).map_err(to_py);
    }
    let arr: PyReadonlyArray2<'_, f64> =
        g.extract().map_err(|_| InputError::new_err("grasps: None, a selection string or an (N, 7) float64 array"))?;
    Ok((grasps_from_array(scene, &arr, labels)?, "array".to_string()))
}

/// Evaluate every grasp of `grasps` on `task` (IK, the three metrics, grip and
/// safety), in parallel, as `postgrasp evaluate` does. `waypoints=False` keeps
/// no per-waypoint record (screening many candidates: the same metrics, faster).
#[pyfunction]
#[pyo3(signature = (scene, task, grasps=None, labels=None, waypoints=true))]
fn evaluate(
    py: Python<'_>,
    scene: &Scene,
    task: &Task,
    grasps: Option<&Bound<'_, PyAny>>,
    labels: Option<Vec<String>>,
    waypoints: bool,
) -> PyResult<Evaluation> {
    let (grasps, grasp_set) = pick_grasps(&scene.inner, grasps, labels)?;
    let (rscene, gravity, rtask) = (scene.inner.clone(), scene.gravity, task.inner.clone());
    let (runs, selection, joints) = run_detached(py, move || {
        let setup = Setup::new(rscene, gravity)?;
        rtask.check_start(&setup.scene.object.base_from_object, &setup.scene.source)?;
        let joints: Vec<String> = setup.chain.joint_names().into_iter().map(str::to_string).collect();
        let inputs = Inputs::new(setup, vec![rtask], grasps, grasp_set, Limits::default());
        let detail = if waypoints { Detail::Waypoints } else { Detail::Summary };
        let results = inputs
            .grasps
            .par_iter()
            .map(|g| evaluate_run_with(&inputs.setup, &inputs.tasks[0], g, detail))
            .collect::<Result<Vec<_>, _>>()?;
        let mut outcomes = outcomes(&inputs, results, Norm::Integral);
        let o = outcomes.remove(0);
        if o.runs.iter().any(|r| matches!(r.status, postgrasp::pipeline::RunStatus::Interrupted)) {
            return Err(postgrasp::Error::Interrupted.into());
        }
        Ok((o.runs, o.selection, joints))
    })?;
    Ok(Evaluation { runs, selection, joints })
}

/// The file a command reads for `scene`, refusing one changed in Python.
fn scene_file(scene: &Scene, what: &str) -> PyResult<Option<PathBuf>> {
    if scene.modified {
        return Err(InputError::new_err(format!(
            "{what}: reads the scene from its file ({}), and this Scene was changed in Python; write it to a TOML file",
            scene.inner.source
        )));
    }
    Ok(scene.path.clone())
}

fn task_file(task: &Task, dir: &std::path::Path) -> PyResult<PathBuf> {
    if let Some(p) = &task.path {
        return Ok(p.clone());
    }
    // An embedded paper task: its text, under its name.
    let p = dir.join(format!("{}.toml", task.inner.name));
    std::fs::write(&p, &task.inner.source_text).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(p)
}

/// `grasps` as a `--grasps` string; an array becomes a candidate file in `dir`.
fn grasps_arg(
    grasps: Option<&Bound<'_, PyAny>>,
    labels: Option<Vec<String>>,
    dir: &std::path::Path,
) -> PyResult<String> {
    let Some(g) = grasps else { return Ok("paper".into()) };
    if let Ok(s) = g.extract::<String>() {
        return Ok(s);
    }
    let arr: PyReadonlyArray2<'_, f64> =
        g.extract().map_err(|_| InputError::new_err("grasps: None, a selection string or an (N, 7) float64 array"))?;
    let shape = arr.shape();
    if shape.len() != 2 || shape[1] != 7 {
        return Err(InputError::new_err(format!("grasps: an (N, 7) array, got shape {shape:?}")));
    }
    let a = arr.as_array();
    let mut text = String::from("id,x,y,z,qx,qy,qz,qw\n");
    for i in 0..shape[0] {
        let id = labels.as_ref().map_or_else(|| format!("g{}", i + 1), |l| l.get(i).cloned().unwrap_or_default());
        let row: Vec<String> = (0..7).map(|j| format!("{:?}", a[[i, j]])).collect();
        text.push_str(&format!("{id},{}\n", row.join(",")));
    }
    let p = dir.join("candidates.csv");
    std::fs::write(&p, text).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(p.display().to_string())
}

fn objectives_arg(objectives: Option<Vec<String>>) -> PyResult<Vec<Objective>> {
    Objective::parse_list(&objectives.map_or_else(|| "tov,tme,tem".to_string(), |o| o.join(",")))
        .map_err(|e| InputError::new_err(format!("objectives: {e}")))
}

fn value_to_py<T: serde::Serialize>(py: Python<'_>, value: &T) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let json = py.import("json")?;
    Ok(json.call_method1("loads", (text,))?.unbind())
}

/// The grasps of `task` compared as a multi-objective problem (feasibility
/// filter, Pareto ranks, weighted sum, knee): `pareto_<task>.json` as Python
/// objects, the same numbers as `postgrasp pareto`.
#[pyfunction]
#[pyo3(signature = (scene, task, grasps=None, objectives=None, weights=None, labels=None))]
fn pareto(
    py: Python<'_>,
    scene: &Scene,
    task: &Task,
    grasps: Option<&Bound<'_, PyAny>>,
    objectives: Option<Vec<String>>,
    weights: Option<Vec<f64>>,
    labels: Option<Vec<String>>,
) -> PyResult<Py<PyAny>> {
    let dir = tempfile::tempdir().map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let runs = RunSet {
        scene: scene_file(scene, "pareto")?,
        tasks: vec![task_file(task, dir.path())?],
        grasps: grasps_arg(grasps, labels, dir.path())?,
        gravity: scene.gravity,
        grasp_model: None,
        allow_large: false,
    };
    let request = study::ParetoRequest { runs, objectives: objectives_arg(objectives)?, weights, integrator: None };
    let out = dir.path().join("out");
    let report = run_detached(py, || study::run(&Comparison::prepare(&request)?, &out, None, &Console::new(true)))?;
    value_to_py(py, &report)
}

/// Every grasp on `samples` variants of an uncertain scene (`vary` as for
/// `--vary`): `robust_<task>.json` as Python objects.
#[pyfunction]
#[pyo3(signature = (scene, task, vary, samples=64, seed=1, grasps=None, objectives=None, weights=None))]
#[allow(clippy::too_many_arguments)]
fn robust(
    py: Python<'_>,
    scene: &Scene,
    task: &Task,
    vary: String,
    samples: usize,
    seed: u32,
    grasps: Option<&Bound<'_, PyAny>>,
    objectives: Option<Vec<String>>,
    weights: Option<Vec<f64>>,
) -> PyResult<Py<PyAny>> {
    let dir = tempfile::tempdir().map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let runs = RunSet {
        scene: scene_file(scene, "robust")?,
        tasks: vec![task_file(task, dir.path())?],
        grasps: grasps_arg(grasps, None, dir.path())?,
        gravity: None,
        grasp_model: None,
        allow_large: false,
    };
    let request = study::RobustRequest {
        runs,
        samples,
        seed,
        vary,
        objectives: objectives_arg(objectives)?,
        weights,
        feasibility: postgrasp::pipeline::robust::Feasibility::Filter,
        integrator: None,
        claims: None,
    };
    let out = dir.path().join("out");
    let reports = run_detached(py, || study::run(&Robustness::prepare(&request)?, &out, None, &Console::new(true)))?;
    // One task: its report.
    value_to_py(py, &reports.and_then(|r| r.into_iter().next()))
}

/// One grasp simulated in rapier with computed-torque control: the
/// simulation summary (`sim_summary.json`'s run) as a dict. The recording is
/// written to `out` when given.
#[pyfunction]
#[pyo3(signature = (scene, task, grasp, out=None, grasp_model=None, mesh_path=Vec::new()))]
fn simulate(
    py: Python<'_>,
    scene: &Scene,
    task: &Task,
    grasp: &Bound<'_, PyAny>,
    out: Option<PathBuf>,
    grasp_model: Option<String>,
    mesh_path: Vec<PathBuf>,
) -> PyResult<Py<PyAny>> {
    let dir = tempfile::tempdir().map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let selection: GraspSelection = if let Ok(n) = grasp.extract::<usize>() {
        GraspSelection::scene_numbers(&[n])
    } else {
        let s: String = grasp.extract().map_err(|_| InputError::new_err("grasp: a number or a selection string"))?;
        s.parse().map_err(|e: String| InputError::new_err(format!("grasp: {e}")))?
    };
    let grasp_model = grasp_model
        .map(|m| m.parse().map_err(|e: String| InputError::new_err(format!("grasp_model: {e}"))))
        .transpose()?;
    let target = out.clone().unwrap_or_else(|| dir.path().join("out"));
    let runs = RunSet {
        scene: scene_file(scene, "simulate")?,
        tasks: vec![task_file(task, dir.path())?],
        grasps: selection.to_string(),
        gravity: None,
        grasp_model,
        allow_large: false,
    };
    let outputs = study::SimOutputs { record: out.is_some(), step_logs: false, mesh_path };
    let request = study::SimulateRequest { runs, outputs };
    let done = run_detached(py, || study::run(&Simulation::prepare(&request)?, &target, None, &Console::new(true)))?;
    value_to_py(py, &done.map(|(summary, _)| summary))
}

/// The analytic core of any serial arm on arrays of joint states: `q`, `v`,
/// `a` of shape (N, n) (v and a default to zeros). Returns a dict of `tau`,
/// `g` (N, n), `M` (N, n, n), `J` (N, 6, n; LOCAL_WORLD_ALIGNED, [linear;
/// angular]) and `pose` (N, 7; x, y, z, qx, qy, qz, qw) of `frame` (default
/// the tip). `payload`: a dict `mass`, `size` (a uniform box, m), `xyz`, `rpy`
/// (its CoM frame in `frame`).
#[pyfunction]
#[pyo3(signature = (urdf, q, v=None, a=None, base=None, tip=None, frame=None, payload=None, gravity=true))]
#[allow(clippy::too_many_arguments)]
fn dynamics<'py>(
    py: Python<'py>,
    urdf: PathBuf,
    q: PyReadonlyArray2<'py, f64>,
    v: Option<PyReadonlyArray2<'py, f64>>,
    a: Option<PyReadonlyArray2<'py, f64>>,
    base: Option<String>,
    tip: Option<String>,
    frame: Option<String>,
    payload: Option<Bound<'py, PyDict>>,
    gravity: bool,
) -> PyResult<Bound<'py, PyDict>> {
    use postgrasp::model::{Chain, ChainOptions, Payload, RobotTree};
    let tree = RobotTree::from_file(&urdf).map_err(|e| to_py(e.into()))?;
    let base = base.unwrap_or_else(|| tree.links[tree.root].name.clone());
    let tip = tip.ok_or_else(|| InputError::new_err("dynamics: tip= names the chain's last link"))?;
    let frame_name = frame.unwrap_or_else(|| tip.clone());
    let mut chain = Chain::new(&tree, &base, &tip, &ChainOptions::default())
        .map_err(|e| to_py(e.into()))?
        .with_gravity(postgrasp::model::gravity_if(gravity));
    let fid = chain.frame_id(&frame_name).map_err(|e| to_py(e.into()))?;
    if let Some(p) = payload {
        let get = |k: &str| -> PyResult<Vec<f64>> {
            p.get_item(k)?.ok_or_else(|| InputError::new_err(format!("payload: missing '{k}'")))?.extract()
        };
        let mass: f64 = p
            .get_item("mass")?
            .ok_or_else(|| InputError::new_err("payload: missing 'mass'"))?
            .extract()
            .map_err(|_| InputError::new_err("payload: 'mass' is a number (kg)"))?;
        let (size, xyz, rpy) = (get("size")?, get("xyz")?, get("rpy")?);
        let ([sx, sy, sz], [x, y, z], [r, pi, ya]) = (&size[..], &xyz[..], &rpy[..]) else {
            return Err(InputError::new_err("payload: mass, size (3), xyz (3), rpy (3)"));
        };
        if !(mass.is_finite() && mass > 0.0) {
            return Err(InputError::new_err(format!("payload: mass must be positive (kg), got {mass:?}")));
        }
        let frame_from_com =
            Pose::from_parts(Translation3::new(*x, *y, *z), postgrasp::spatial::rotation_from_rpy([*r, *pi, *ya]));
        chain = chain
            .with_payload(&Payload::uniform_box(&frame_name, frame_from_com, mass, Vector3::new(*sx, *sy, *sz)))
            .map_err(|e| to_py(e.into()))?;
    }
    let n = chain.nv();
    let shape = q.shape().to_vec();
    if shape.len() != 2 || shape[1] != n {
        return Err(InputError::new_err(format!(
            "q: an (N, {n}) array for the {n} joints {} -> {}, got shape {shape:?}",
            base, tip
        )));
    }
    let rows = shape[0];
    let flat = |x: &Option<PyReadonlyArray2<'py, f64>>, name: &str| -> PyResult<Vec<f64>> {
        match x {
            None => Ok(vec![0.0; rows * n]),
            Some(x) if x.shape() == shape.as_slice() => Ok(x.as_array().iter().copied().collect()),
            Some(x) => Err(InputError::new_err(format!("{name}: shape {:?}, q has {shape:?}", x.shape()))),
        }
    };
    let (qs, vs, as_): (Vec<f64>, Vec<f64>, Vec<f64>) =
        (q.as_array().iter().copied().collect(), flat(&v, "v")?, flat(&a, "a")?);
    if let Some((k, x)) = qs.iter().chain(&vs).chain(&as_).enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(InputError::new_err(format!("the states hold {x:?} (element {k}), not a finite number")));
    }
    let joints: Vec<String> = chain.joint_names().into_iter().map(str::to_string).collect();
    let (tau, g, m, j, pose) = run_detached(py, move || {
        use postgrasp::dynamics::{crba, gravity_torques, rnea};
        use postgrasp::kinematics::{frame_jacobian, frame_placement, ReferenceFrame};
        let mut d = postgrasp::Data::new(&chain);
        let (mut tau, mut g, mut m, mut j, mut pose) = (vec![], vec![], vec![], vec![], vec![]);
        for k in 0..rows {
            if interrupt::requested() {
                return Err(postgrasp::Error::Interrupted.into());
            }
            let (q, v, a) = (&qs[k * n..(k + 1) * n], &vs[k * n..(k + 1) * n], &as_[k * n..(k + 1) * n]);
            tau.extend_from_slice(rnea(&chain, &mut d, q, v, a).as_slice());
            g.extend_from_slice(gravity_torques(&chain, &mut d, q).as_slice());
            m.extend(crba(&chain, &mut d, q).transpose().iter().copied());
            j.extend(
                frame_jacobian(&chain, &mut d, q, fid, ReferenceFrame::LocalWorldAligned).transpose().iter().copied(),
            );
            pose.extend(pose7(&frame_placement(&chain, &mut d, q, fid)));
        }
        Ok((tau, g, m, j, pose))
    })?;
    let d = PyDict::new(py);
    let arr2 = |v: Vec<f64>, c: usize| numpy::ndarray::Array2::from_shape_vec((rows, c), v).expect("rows x cols");
    let arr3 = |v: Vec<f64>, r: usize| numpy::ndarray::Array3::from_shape_vec((rows, r, n), v).expect("rows x r x n");
    d.set_item("tau", arr2(tau, n).into_pyarray(py))?;
    d.set_item("g", arr2(g, n).into_pyarray(py))?;
    let mm: Bound<'py, PyArray3<f64>> = arr3(m, n).into_pyarray(py);
    d.set_item("M", mm)?;
    d.set_item("J", arr3(j, 6).into_pyarray(py))?;
    d.set_item("pose", arr2(pose, 7).into_pyarray(py))?;
    d.set_item("joints", joints)?;
    Ok(d)
}

/// postgrasp's Rust core.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Scene>()?;
    m.add_class::<Task>()?;
    m.add_class::<Evaluation>()?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(pareto, m)?)?;
    m.add_function(wrap_pyfunction!(robust, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics, m)?)?;
    Ok(())
}
