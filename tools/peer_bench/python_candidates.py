#!/usr/bin/env python3
"""The 92 top-face candidates of `cargo bench --bench candidates` (task 1, the
reference integrator, both cores) evaluated from Python through the package
(`pip install ./python`), for the ratio on docs/benchmarks.md. Run it
alternated with the criterion bench in one session:

    cargo bench --bench candidates -- candidates/rk4
    python3 tools/peer_bench/python_candidates.py          # waypoints=False, as the bench keeps none
    python3 tools/peer_bench/python_candidates.py --waypoints
"""
import statistics
import sys
import time

import numpy as np

import postgrasp

keep = "--waypoints" in sys.argv
if "--one-core" in sys.argv:
    assert __import__("os").environ.get("RAYON_NUM_THREADS") == "1", "set RAYON_NUM_THREADS=1 for --one-core"
scene, task = postgrasp.Scene.paper(), postgrasp.Task.paper(1)
dense = postgrasp.pareto(scene, task, "dense")
top = [c for c in dense["candidates"] if c["label"].startswith("top close-x")]
assert len(top) == 92, len(top)
poses = np.array([c["position_in_object"] + c["quaternion_in_object"] for c in top])
postgrasp.evaluate(scene, task, poses, waypoints=keep)  # warm-up
times = []
for _ in range(9):
    t0 = time.perf_counter()
    postgrasp.evaluate(scene, task, poses, waypoints=keep)
    times.append(time.perf_counter() - t0)
med = statistics.median(times)
print(f"postgrasp.evaluate, 92 candidates, waypoints={keep}: median {1e3 * med:.1f} ms, {92 / med:.0f} per s")
