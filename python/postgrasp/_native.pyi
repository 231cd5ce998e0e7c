"""Type stubs of postgrasp's Rust core (python/src/lib.rs)."""
from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class InputError(ValueError):
    """Bad input: the file, field or value is named in the message (the CLI's exit code 2)."""

class Scene:
    """A scene: robot, table, object, grasps and gripper (a `scenes/*.toml` file)."""

    @staticmethod
    def from_toml(path: Union[str, PathLike[str]]) -> "Scene":
        """Read and validate a scene file (as `--scene`); its robot's URDF is relative to it."""
    @staticmethod
    def paper() -> "Scene":
        """The embedded paper scene: Baxter's left arm, the 0.4 kg cuboid, 10 grasps."""
    @property
    def source(self) -> str:
        """Where it came from."""
    @property
    def description(self) -> str:
        """Its `description`."""
    object_position: npt.NDArray[np.float64]
    """The object's CoM in the base frame (m), shape (3,); settable."""
    object_mass: float
    """The object's mass (kg); setting it scales the inertia with it."""
    gravity: Optional[bool]
    """None (the scene's `[robot] gravity`), True or False."""
    integrator: str
    """The IK integrator: "rk4" (the reference) or "taylor" (screening)."""
    def grasp_poses(self) -> npt.NDArray[np.float64]:
        """The scene's grasps, an (N, 7) array of tool poses in the object frame (x, y, z, qx, qy, qz, qw)."""

class Task:
    """The object's motion after the grasp (a `tasks/*.toml` file)."""

    @staticmethod
    def from_toml(path: Union[str, PathLike[str]]) -> "Task":
        """Read and validate a task file (segments, or `path = "FILE"` timed poses)."""
    @staticmethod
    def paper(n: int) -> "Task":
        """The paper's task n (1, 2 or 3), embedded."""
    @property
    def name(self) -> str:
        """Its name (the file's stem)."""
    @property
    def duration(self) -> float:
        """Duration (s)."""
    @property
    def phases(self) -> List[str]:
        """The phases' (segments') names."""

class Evaluation:
    """The result of :func:`evaluate`: per grasp, in the grasps' order; NaN where a run failed."""

    labels: List[str]
    numbers: List[int]
    status: List[str]
    """`ok`, `ik_failed`, `joint_limit`, ... per grasp."""
    detail: List[str]
    """The status in words (a failure's reason, phase and waypoint)."""
    h_tov: npt.NDArray[np.float64]
    """∫ a² ds, the task-oriented velocity manipulability (larger is better)."""
    h_tme: npt.NDArray[np.float64]
    """∫ τᵀτ ds of arm + object (N²·m²; smaller is better)."""
    h_tem: npt.NDArray[np.float64]
    """∫ m_e ds, the effective mass along the motion (kg; smaller is better)."""
    safe_time: npt.NDArray[np.float64]
    """The task's duration at the permissible speeds of `[safety]` (s)."""
    grip_margin: npt.NDArray[np.float64]
    """Available over required squeeze force (NaN without `[gripper] force` and `friction`)."""
    best_tov: Optional[int]
    best_tme: Optional[int]
    best_tem: Optional[int]
    verdict: str
    joints: List[str]
    def waypoints(self, i: int) -> Dict[str, Any]:
        """Grasp i's (0-based) waypoints: t, s (N,); q, v, a, tau (N, n); tov_a2, effort, effective_mass (N,); phase."""
    def __len__(self) -> int: ...

Grasps = Union[None, str, npt.NDArray[np.float64]]

def evaluate(
    scene: Scene, task: Task, grasps: Grasps = None, labels: Optional[Sequence[str]] = None, waypoints: bool = True
) -> Evaluation:
    """Every grasp on the task: IK, the three metrics, grip and safety, as `postgrasp evaluate`.

    waypoints=False keeps no per-waypoint record (screening: the same metrics, faster;
    `Evaluation.waypoints` then raises).

    grasps: None (the scene's), a selection ("dense", "paper:1,4", a candidate file) or an
    (N, 7) float64 array of tool poses in the object frame (x, y, z, qx, qy, qz, qw).
    """

def pareto(
    scene: Scene,
    task: Task,
    grasps: Grasps = None,
    objectives: Optional[Sequence[str]] = None,
    weights: Optional[Sequence[float]] = None,
    labels: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """The grasps as a multi-objective problem: `pareto_<task>.json` as Python objects."""

def robust(
    scene: Scene,
    task: Task,
    vary: str,
    samples: int = 64,
    seed: int = 1,
    grasps: Grasps = None,
    objectives: Optional[Sequence[str]] = None,
    weights: Optional[Sequence[float]] = None,
) -> Dict[str, Any]:
    """Every grasp on sampled variants of an uncertain scene: `robust_<task>.json` as Python objects."""

def simulate(
    scene: Scene,
    task: Task,
    grasp: Union[int, str],
    out: Optional[Union[str, PathLike[str]]] = None,
    grasp_model: Optional[str] = None,
    mesh_path: Sequence[Union[str, PathLike[str]]] = (),
) -> Dict[str, Any]:
    """One grasp in the rapier simulation: its summary; the MCAP recording written to `out` when given
    (`mesh_path`: folders where it looks for the URDF's visual meshes first, as `--mesh-path`)."""

def dynamics(
    urdf: Union[str, PathLike[str]],
    q: npt.NDArray[np.float64],
    v: Optional[npt.NDArray[np.float64]] = None,
    a: Optional[npt.NDArray[np.float64]] = None,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    frame: Optional[str] = None,
    payload: Optional[Dict[str, Any]] = None,
    gravity: bool = True,
) -> Dict[str, Any]:
    """The analytic core on (N, n) joint states: tau, g (N, n), M (N, n, n), J (N, 6, n), pose (N, 7)."""
