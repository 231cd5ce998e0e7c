#!/usr/bin/env python3
"""Choose a grasp for a post-grasp motion from Python: a robot and an object
from a scene file, a planner's grasps as a NumPy array, the three metrics per
grasp, and the Pareto front (plotted if matplotlib is installed).

    pip install ./python
    python examples/python/choose_grasp.py [scenes/panda.toml tasks/pour.toml]
"""
import sys
from pathlib import Path

import numpy as np

import postgrasp

repo = Path(__file__).resolve().parents[2]
scene = postgrasp.Scene.from_toml(sys.argv[1] if len(sys.argv) > 1 else repo / "scenes/panda.toml")
task = postgrasp.Task.from_toml(sys.argv[2] if len(sys.argv) > 2 else repo / "tasks/pour.toml")

# A planner's grasps: here the scene's own top grasps, shifted along the edge
# and turned about the approach axis by up to 1 degree, as (N, 7) tool poses in
# the object frame (x, y, z, qx, qy, qz, qw).
base = scene.grasp_poses()
rng = np.random.default_rng(7)
planner = []
for pose in base:
    for _ in range(3):
        p = pose.copy()
        p[1] += rng.uniform(-0.01, 0.01)
        turn = np.radians(rng.uniform(-1, 1)) / 2  # about the tool z axis: q * (0, 0, sin, cos)
        x, y, z, w = p[3:]
        s, c = np.sin(turn), np.cos(turn)
        p[3:] = [x * c + y * s, y * c - x * s, z * c + w * s, w * c - z * s]
        planner.append(p)
planner = np.array(planner)
labels = [f"planner{i}" for i in range(len(planner))]

result = postgrasp.evaluate(scene, task, planner, labels=labels)
print(result)
for i in np.argsort(-result.h_tov)[:5]:
    print(f"{result.labels[i]:>10}  {result.status[i]:<10}  H_TOV {result.h_tov[i]:.5f}  "
          f"H_TME {result.h_tme[i]:.1f}  H_TEM {result.h_tem[i]:.4f}")

front = postgrasp.pareto(scene, task, planner, objectives=["tov", "tme", "tem"], labels=labels)
chosen = front["front"]  # grasp numbers, 1-based
print(f"pareto: {front['feasible_count']} of {front['candidate_count']} feasible (rejected: {front['rejected_by']})")
print("Pareto front:", [front["candidates"][k - 1]["label"] for k in chosen], "knee:", front["knee"])

try:
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
ok = np.isfinite(result.h_tov)
plt.scatter(result.h_tme[ok], result.h_tov[ok], c="0.6", label="feasible")
idx = [k - 1 for k in chosen]
plt.scatter(result.h_tme[idx], result.h_tov[idx], c="C3", label="Pareto front")
plt.xlabel("H_TME (N²·m²)")
plt.ylabel("H_TOV")
plt.legend()
plt.title(f"{task.name}: {len(planner)} planner grasps")
plt.savefig("choose_grasp.png", dpi=120)
print("wrote choose_grasp.png")
