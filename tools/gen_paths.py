#!/usr/bin/env python3
"""Path files (`path = "FILE"` tasks) that postgrasp ships, written from closed
forms with NumPy only, so they are independent of postgrasp's own time laws:

- tasks/task1_path.csv: the paper's task 1 (lift 0.10 m, move +0.10 x -0.20 y,
  put down 0.10 m; minimum jerk over 1.5, 3.0 and 1.5 s) as 200 Hz timed poses
  relative to the grasp, with its three phases. `tests/turning.rs` checks that
  it reproduces task 1's metrics.
- tasks/pour_demo.csv: a pour as a demonstration would record it: the box of
  scenes/panda.toml (0.06 x 0.3 x 0.15 m) lifted 0.12 m, tipped 95 degrees
  over the rim of its top face at its +y end (object point (0, 0.15, 0.075),
  about -x), held, turned back and put down,
  sampled at an irregular ~120 Hz (jitter +-25 %), with tracker noise
  (0.3 mm, 0.15 degrees RMS, a motion-capture rigid body), then smoothed by a Gaussian kernel (sigma 60 ms,
  the data mirrored at both ends, where the object rests) as one would before
  using it. Seeded: the same file every run.

    python3 tools/gen_paths.py        # writes both files under tasks/
"""
import numpy as np


def min_jerk(tau):
    tau = np.clip(tau, 0.0, 1.0)
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


def rotvec_to_quat(r):
    """(qx, qy, qz, qw) of rotation vectors r (n x 3)."""
    th = np.linalg.norm(r, axis=1)
    half = 0.5 * th
    k = np.where(th > 1e-12, np.sin(half) / np.where(th > 1e-12, th, 1.0), 0.5)
    return np.column_stack([r * k[:, None], np.cos(half)])


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def write(path, header, rows, phases):
    with open(path, "w") as f:
        f.write(header + "\n")
        for row, ph in zip(rows, phases):
            f.write(",".join(f"{x:.10g}" for x in row) + f",{ph}\n")


def task1():
    legs = [("lift", [0.0, 0.0, 0.10], 1.5), ("move", [0.10, -0.20, 0.0], 3.0), ("place", [0.0, 0.0, -0.10], 1.5)]
    total = sum(d for _, _, d in legs)
    n = int(round(total * 200))
    t = np.arange(n + 1) / 200.0
    pos = np.zeros((n + 1, 3))
    phase = []
    start, offset = 0.0, np.zeros(3)
    for k, tk in enumerate(t):
        acc, begin = np.zeros(3), 0.0
        for i, (name, d, dur) in enumerate(legs):
            if tk < begin + dur - 1e-12 or i == len(legs) - 1:
                pos[k] = acc + np.array(d) * min_jerk((tk - begin) / dur)
                phase.append(name)
                break
            acc += np.array(d)
            begin += dur
    quat = np.tile([0.0, 0.0, 0.0, 1.0], (n + 1, 1))
    write("tasks/task1_path.csv", "t,x,y,z,qx,qy,qz,qw,phase", np.column_stack([t, pos, quat]), phase)


def pour_demo():
    rng = np.random.default_rng(20261217)
    # Phases: rest, lift, tilt, hold, untilt, put down, rest (s).
    plan = [("lift", 0.4 + 1.4), ("tilt", 3.0), ("hold", 0.6), ("return", 3.0), ("place", 1.4 + 0.4)]
    total = sum(d for _, d in plan)
    dt = []
    t = 0.0
    while t < total:
        step = (1.0 / 120.0) * rng.uniform(0.75, 1.25)
        t += step
        dt.append(step)
    t = np.concatenate([[0.0], np.cumsum(dt)])
    t = t[t < total]
    t = np.append(t, total)
    lift, angle = 0.12, -np.radians(95.0)
    s_lift = min_jerk((t - 0.4) / 1.4) - min_jerk((t - (total - 1.8)) / 1.4)
    s_tilt = min_jerk((t - 1.8) / 3.0) - min_jerk((t - 5.4) / 3.0)
    pivot0 = np.array([0.0, 0.15, 0.075])  # the rim in the object frame (= base axes at the grasp)
    pos, rot = np.zeros((len(t), 3)), np.zeros((len(t), 3))
    for k in range(len(t)):
        r = rot_x(angle * s_tilt[k])
        c = pivot0 + np.array([0.0, 0.0, lift * s_lift[k]])  # the rim, lifted
        pos[k] = c - r @ pivot0                                  # the CoM, turned about the rim
        rot[k] = [angle * s_tilt[k], 0.0, 0.0]
    # The tracker's noise, then the smoothing a user would apply.
    pos_n = pos + rng.normal(0.0, 0.0003, pos.shape)
    rot_n = rot + rng.normal(0.0, np.radians(0.15), rot.shape)
    sigma = 0.06
    # Mirrored at both ends (the object rests there): the smoothed motion then
    # starts and ends at rest, as the path's interpolant assumes.
    tm = np.concatenate([-t[:0:-1], t, 2 * total - t[-2::-1]])
    w = np.exp(-0.5 * ((t[:, None] - tm[None, :]) / sigma) ** 2)
    w /= w.sum(axis=1, keepdims=True)
    mirror = lambda y: np.concatenate([y[:0:-1], y, y[-2::-1]])
    pos_s, rot_s = w @ mirror(pos_n), w @ mirror(rot_n)
    # A relative path starts at the grasp: the smoothed first row is the reference.
    # (The turn stays about x, so rotation vectors subtract.)
    pos_s -= pos_s[0]
    rot_s -= rot_s[0]
    names = []
    edges = np.cumsum([d for _, d in plan])
    for tk in t:
        i = int(np.searchsorted(edges, tk, side="right"))
        names.append(plan[min(i, len(plan) - 1)][0])
    quat = rotvec_to_quat(rot_s)
    write("tasks/pour_demo.csv", "t,x,y,z,qx,qy,qz,qw,phase", np.column_stack([t, pos_s, quat]), names)


if __name__ == "__main__":
    task1()
    pour_demo()
