"""postgrasp from Python against the CLI (bit for bit), Pinocchio's golden
values (tests/fixtures, 1e-9) and bad input. Run from the repository root:

    python -m pytest python/tests

The CLI binary is target/release/postgrasp (built by the README's test command),
or POSTGRASP_BIN.
"""
import csv
import json
import os
import signal
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import postgrasp

REPO = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("POSTGRASP_BIN", REPO / "target" / "release" / "postgrasp"))


def cli(*args, cwd=REPO):
    if not BIN.exists():
        subprocess.run(["cargo", "build", "--release", "--locked", "--quiet"], cwd=REPO, check=True)
    return subprocess.run([str(BIN), *map(str, args)], cwd=cwd, check=True, capture_output=True, text=True)


def summary_runs(out):
    return json.loads((Path(out) / "report" / "summary.json").read_text())["runs"]


@pytest.mark.parametrize("n", [1, 2, 3])
def test_evaluate_equals_the_cli_bit_for_bit(tmp_path, n):
    cli("evaluate", "--quiet", "--task", REPO / f"tasks/task{n}.toml", "--out", tmp_path)
    runs = summary_runs(tmp_path)
    r = postgrasp.evaluate(postgrasp.Scene.paper(), postgrasp.Task.paper(n))
    assert r.status == [x["status"] for x in runs]
    for key in ["h_tov", "h_tme", "h_tem", "safe_time"]:
        want = np.array([x["metrics"][key] for x in runs])
        assert np.array_equal(getattr(r, key), want), key
    assert r.labels == [x["label"] for x in runs]
    assert r.best_tov == 10 if n == 1 else r.best_tov is not None


def test_grasps_as_an_array_are_the_scene_grasps(tmp_path):
    scene, task = postgrasp.Scene.paper(), postgrasp.Task.paper(2)
    poses = scene.grasp_poses()
    assert poses.shape == (10, 7) and poses.dtype == np.float64
    a = postgrasp.evaluate(scene, task)
    b = postgrasp.evaluate(scene, task, poses, labels=[f"p{i}" for i in range(10)])
    # The same grasps to rounding (the array's quaternions, the scene's rpy).
    assert np.allclose(a.h_tme, b.h_tme, rtol=1e-9, atol=0) and b.labels[3] == "p3"
    # A planner's candidate file through the CLI equals the same poses as an array.
    lines = [x for x in open(REPO / "scenes/example_candidates.csv") if not x.startswith("#")]
    rows = list(csv.DictReader(lines))
    arr = np.array([[float(r[k]) for k in ["x", "y", "z", "qx", "qy", "qz", "qw"]] for r in rows])
    cli("evaluate", "--quiet", "--task", REPO / "tasks/task2.toml", "--grasps", REPO / "scenes/example_candidates.csv", "--out", tmp_path)
    runs = summary_runs(tmp_path)
    c = postgrasp.evaluate(scene, task, arr, labels=[r["id"] for r in rows])
    assert c.status == [x["status"] for x in runs]
    assert np.array_equal(c.h_tov, np.array([x["metrics"]["h_tov"] if x["metrics"] else np.nan for x in runs]), equal_nan=True)


def test_waypoints_are_arrays():
    r = postgrasp.evaluate(postgrasp.Scene.paper(), postgrasp.Task.paper(1), "paper:6")
    w = r.waypoints(0)
    assert w["q"].shape == (301, 7) and w["tau"].shape == (301, 7) and w["t"][-1] == 6.0
    assert w["q"].flags["C_CONTIGUOUS"] and w["effective_mass"].shape == (301,)
    assert r.joints[0] == "left_s0"


def test_pareto_equals_the_cli(tmp_path):
    cli("pareto", "--quiet", "--task", REPO / "tasks/task1.toml", "--grasps", "dense", "--out", tmp_path)
    want = json.loads((tmp_path / "report" / "pareto_task1.json").read_text())
    got = postgrasp.pareto(postgrasp.Scene.paper(), postgrasp.Task.from_toml(REPO / "tasks/task1.toml"), "dense")
    assert got == want


def test_simulate_returns_the_summary(tmp_path):
    s = postgrasp.simulate(postgrasp.Scene.paper(), postgrasp.Task.paper(3), 6, out=tmp_path)
    assert s["status"] == "ok" and s["max_tracking_error"] < 1e-4
    assert (tmp_path / "task3_g06.mcap").exists()


@pytest.mark.parametrize("robot", ["panda", "ur5"])
def test_dynamics_equals_pinocchio(robot):
    fx = json.loads((REPO / f"tests/fixtures/pinocchio_{robot}.json").read_text())
    for payload in [False, True]:
        for gravity in [True, False]:
            cases = [c for c in fx["cases"] if c["payload"] == payload and c["gravity"] == gravity]
            if not cases:
                continue
            q, v, a = (np.array([c[k] for c in cases]) for k in ["q", "v", "a"])
            d = postgrasp.dynamics(REPO / fx["urdf"], q, v, a, base=fx["base"], tip=fx["tip"],
                                   payload=fx["payload"] if payload else None, gravity=gravity)
            for k, c in enumerate(cases):
                for key, got in [("tau", d["tau"][k]), ("g", d["g"][k]), ("M", d["M"][k]),
                                 ("J", d["J"][k]), ("position", d["pose"][k][:3])]:
                    want = np.array(c[key]["local_world_aligned"] if key == "J" else c[key])
                    err = np.max(np.abs(got - want) / np.maximum(np.abs(want), 1.0))
                    assert err <= 1e-9, f"{robot} payload={payload} gravity={gravity} {key}: {err:e}"


def test_dynamics_equals_the_cli_bit_for_bit(tmp_path):
    cli("dynamics", "--urdf", "urdf/panda.urdf", "--tip", "panda_hand_tcp", "--input", "examples/states/panda.csv",
        "--output", tmp_path / "d.csv")
    rows = list(csv.DictReader(open(tmp_path / "d.csv")))
    joints = [f"panda_joint{i}" for i in range(1, 8)]
    state = lambda p: np.array([[float(r[f"{p}_{j}"]) for j in joints] for r in rows])
    d = postgrasp.dynamics(REPO / "urdf/panda.urdf", state("q"), state("v"), state("a"), tip="panda_hand_tcp")
    tau = np.array([[float(r[f"tau_{j}"]) for j in joints] for r in rows])
    m = np.array([[[float(r[f"M_{i}_{j}"]) for j in range(7)] for i in range(7)] for r in rows])
    xyz = np.array([[float(r[k]) for k in "xyz"] for r in rows])
    assert np.array_equal(d["tau"], tau) and np.array_equal(d["M"], m) and np.array_equal(d["pose"][:, :3], xyz)


def test_bad_input_raises_input_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((REPO / "scenes/paper.toml").read_text().replace("mass = 0.4", "mass = -1.0", 1)
                   .replace('"../urdf/baxter.urdf"', f'"{REPO}/urdf/baxter.urdf"'))
    with pytest.raises(postgrasp.InputError, match="mass"):
        postgrasp.Scene.from_toml(bad)
    assert issubclass(postgrasp.InputError, ValueError)
    with pytest.raises(postgrasp.InputError, match=r"\(N, 7\)"):
        postgrasp.evaluate(postgrasp.Scene.paper(), postgrasp.Task.paper(1), np.zeros((3, 6)))
    with pytest.raises(postgrasp.InputError, match="no paper task 4"):
        postgrasp.Task.paper(4)
    with pytest.raises(postgrasp.InputError, match="no grasp 11"):
        postgrasp.evaluate(postgrasp.Scene.paper(), postgrasp.Task.paper(1), "paper:11")
    with pytest.raises(postgrasp.InputError, match="q: an"):
        postgrasp.dynamics(REPO / "urdf/panda.urdf", np.zeros((2, 3)), tip="panda_hand_tcp")
    scene = postgrasp.Scene.paper()
    scene.object_mass = 0.8
    with pytest.raises(postgrasp.InputError, match="changed in Python"):
        postgrasp.pareto(scene, postgrasp.Task.paper(1))


def test_setters_change_the_results():
    scene, task = postgrasp.Scene.paper(), postgrasp.Task.paper(1)
    base = postgrasp.evaluate(scene, task, "paper:5")
    scene.object_mass = 0.8
    heavier = postgrasp.evaluate(scene, task, "paper:5")
    assert heavier.h_tme[0] > base.h_tme[0]
    scene.object_mass = 0.4
    scene.gravity = False
    assert postgrasp.evaluate(scene, task, "paper:5").h_tme[0] < base.h_tme[0]
    assert np.allclose(scene.object_position, [0.68, 0.46, -0.10])


def test_ctrl_c_interrupts_and_the_next_call_runs():
    scene, task = postgrasp.Scene.paper(), postgrasp.Task.paper(1)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        postgrasp.evaluate(scene, task, "dense")
    assert time.monotonic() - start < 1.5
    r = postgrasp.evaluate(scene, task, "paper:1")
    assert r.status == ["ok"]


def test_robust_equals_the_cli(tmp_path):
    vary = "object.position=0.01,object.yaw_deg=3"
    cli("robust", "--quiet", "--task", REPO / "tasks/task1.toml", "--vary", vary, "--samples", "4", "--seed", "3",
        "--out", tmp_path)
    want = json.loads((tmp_path / "report" / "robust_task1.json").read_text())
    got = postgrasp.robust(postgrasp.Scene.paper(), postgrasp.Task.from_toml(REPO / "tasks/task1.toml"), vary,
                           samples=4, seed=3)
    assert got == want


def test_a_turning_task_and_its_path_file():
    scene = postgrasp.Scene.from_toml(REPO / "scenes/panda.toml")
    a = postgrasp.evaluate(postgrasp.Scene.paper(), postgrasp.Task.from_toml(REPO / "tasks/task1_path.toml"))
    b = postgrasp.evaluate(postgrasp.Scene.paper(), postgrasp.Task.paper(1))
    assert np.allclose(a.h_tov, b.h_tov, rtol=1e-5, atol=0)
    pour = postgrasp.Task.from_toml(REPO / "tasks/pour.toml")
    assert pour.phases == ["lift", "tilt", "return"]
    assert postgrasp.evaluate(scene, pour).status == ["ok"] * 10
