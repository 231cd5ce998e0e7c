#!/usr/bin/env python3
"""Pinocchio's inverse dynamics on a turning path (issue 28): the Panda of its
maker's URDF (tests/fixtures/reference/panda_description) carries the box of
scenes/panda.toml through tasks/pour.toml, tipped 100 degrees over its rim, at
the joint states postgrasp's IK produced. Written once and committed as
tests/fixtures/pinocchio_pour.json; CI does not need Pinocchio.

    pip install pin==4.1.0
    cargo run --release -- evaluate --scene scenes/panda.toml --task tasks/pour.toml \\
        --grasps paper:4 --out /tmp/pour --quiet
    python3 tools/pinocchio_turning.py /tmp/pour/waypoints/pour_g04.csv > tests/fixtures/pinocchio_pour.json

From the waypoint file it takes q, v, a and the grasp and object poses (the
object is fixed in the hand: one tool-from-object transform); nothing else.
Pinocchio then gives, at every 8th waypoint and at the three with the largest
joint accelerations, the joint torques of arm + box (RNEA), and the box's CoM
acceleration and angular acceleration (its frame's classical acceleration,
LOCAL_WORLD_ALIGNED) from q, v, a: tests/turning.rs compares the first with
postgrasp's RNEA and the second with the task's closed-form turning motion.
"""
import csv
import json
import sys

import numpy as np
import pinocchio as pin

URDF = "tests/fixtures/reference/panda_description/urdf/panda.urdf"
TIP = "panda_hand_tcp"
MASS, SIZE = 0.4, (0.06, 0.3, 0.15)  # scenes/panda.toml [object]


def quat_pose(row, prefix):
    x, y, z = (float(row[prefix + k]) for k in "xyz")
    qx, qy, qz, qw = (float(row[prefix + k]) for k in ("qx", "qy", "qz", "qw"))
    return pin.SE3(pin.Quaternion(qw, qx, qy, qz).normalized().matrix(), np.array([x, y, z]))


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    full = pin.buildModelFromUrdf(URDF)
    keep, j = set(), full.frames[full.getFrameId(TIP)].parentJoint
    while j > 0:
        keep.add(j)
        j = full.parents[j]
    model = pin.buildReducedModel(full, [j for j in range(1, full.njoints) if j not in keep], pin.neutral(full))
    names = [model.names[i] for i in range(1, model.njoints)]
    tool_from_obj = quat_pose(rows[0], "").inverse() * quat_pose(rows[0], "obj_")
    for r in rows[:: max(1, len(rows) // 20)]:
        other = quat_pose(r, "").inverse() * quat_pose(r, "obj_")
        assert np.allclose(other.homogeneous, tool_from_obj.homogeneous, atol=1e-9), "the box moves in the hand"
    sx, sy, sz = SIZE
    inertia = pin.Inertia(MASS, np.zeros(3), np.diag([sy**2 + sz**2, sx**2 + sz**2, sx**2 + sy**2]) * MASS / 12)
    f = model.frames[model.getFrameId(TIP)]
    placement = f.placement * tool_from_obj
    model.appendBodyToJoint(f.parentJoint, inertia, placement)
    model.addFrame(pin.Frame("box", f.parentJoint, f.parentFrame, placement, pin.FrameType.OP_FRAME))
    data = model.createData()
    box = model.getFrameId("box")
    state = lambda r, p: np.array([float(r[f"{p}_{n}"]) for n in names])
    peak = sorted(range(len(rows)), key=lambda k: -np.abs(state(rows[k], "a")).max())[:3]
    picks = sorted(set(range(0, len(rows), 8)) | set(peak))
    cases = []
    for k in picks:
        r = rows[k]
        q, v, a = state(r, "q"), state(r, "v"), state(r, "a")
        tau = pin.rnea(model, data, q, v, a)
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)
        acc = pin.getFrameClassicalAcceleration(model, data, box, pin.LOCAL_WORLD_ALIGNED)
        cases.append({"waypoint": k, "t": float(r["t"]), "phase": r["phase"], "q": q.tolist(), "v": v.tolist(),
                      "a": a.tolist(), "tau": tau.tolist(),
                      "object_accel": np.concatenate([acc.linear, acc.angular]).tolist(),
                      "object_position": data.oMf[box].translation.tolist()})
    out = {"generator": f"tools/pinocchio_turning.py, pinocchio {pin.__version__}", "urdf": URDF, "tip": TIP,
           "task": "tasks/pour.toml", "scene": "scenes/panda.toml", "grasp": 4, "joints": names,
           "box": {"mass": MASS, "size": SIZE, "tool_from_object": tool_from_obj.homogeneous.tolist()},
           "cases": cases}
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
