#!/usr/bin/env python3
"""Golden values for postgrasp's analytic core from an independent implementation.

Pinocchio (PyPI package `pin`, tested with 4.1.0) loads Rethink's reference URDF
(tests/fixtures/reference/baxter_description/urdf/baxter.urdf, not postgrasp's own
file), locks every joint but one arm's seven at 0, and evaluates random states
within the joint limits. Written once and committed as
tests/fixtures/pinocchio_baxter.json; CI does not need Pinocchio.

    pip install pin==4.1.0
    python3 tools/pinocchio_golden.py > tests/fixtures/pinocchio_baxter.json
    python3 tools/pinocchio_golden.py panda > tests/fixtures/pinocchio_panda.json
    python3 tools/pinocchio_golden.py ur5 > tests/fixtures/pinocchio_ur5.json

For the Panda and the UR5 (the makers' files as published) the chain is the
arm from `base` to `tip` with every other joint (the Panda's fingers) locked at
0; the states are random within the joint limits (the UR5's ±2π joints within ±π).
"""
import json
import sys

import numpy as np
import pinocchio as pin

REF = "tests/fixtures/reference/baxter_description/urdf/baxter.urdf"
ARM = ["s0", "s1", "e0", "e1", "w0", "w1", "w2"]
# A 0.4 kg box 0.15 x 0.5 x 0.2 m, offset and rotated in the tool frame.
PAYLOAD = {"mass": 0.4, "size": [0.15, 0.5, 0.2], "xyz": [0.01, -0.02, 0.05], "rpy": [0.1, 0.2, 0.3]}


def reduced(full, side):
    keep = {f"{side}_{j}" for j in ARM}
    lock = [full.getJointId(n) for n in full.names[1:] if n not in keep]
    return pin.buildReducedModel(full, lock, pin.neutral(full))


def with_payload(model, frame):
    m = model.copy()
    f = m.frames[m.getFrameId(frame)]
    sx, sy, sz = PAYLOAD["size"]
    mass = PAYLOAD["mass"]
    inertia = pin.Inertia(mass, np.zeros(3), np.diag([sy**2 + sz**2, sx**2 + sz**2, sx**2 + sy**2]) * mass / 12)
    frame_from_com = pin.SE3(pin.rpy.rpyToMatrix(*PAYLOAD["rpy"]), np.array(PAYLOAD["xyz"]))
    m.appendBodyToJoint(f.parentJoint, inertia, f.placement * frame_from_com)
    return m


def case(model, frame, q, v, a, u, gravity):
    model = model.copy()
    if not gravity:
        model.gravity = pin.Motion.Zero()
    d = model.createData()
    tau = pin.rnea(model, d, q, v, a).copy()
    nle = pin.nonLinearEffects(model, d, q, v).copy()
    g = pin.computeGeneralizedGravity(model, d, q).copy()
    M = pin.crba(model, d, q)
    M = np.triu(M) + np.triu(M, 1).T
    pin.computeJointJacobians(model, d, q)
    pin.updateFramePlacements(model, d)
    fid = model.getFrameId(frame)
    oMf = d.oMf[fid]
    J = {name: pin.getFrameJacobian(model, d, fid, rf).tolist()
         for name, rf in [("world", pin.WORLD), ("local", pin.LOCAL), ("local_world_aligned", pin.LOCAL_WORLD_ALIGNED)]}
    Jl = np.array(J["local_world_aligned"])
    lam_inv = Jl @ np.linalg.solve(M, Jl.T)
    un = u / np.linalg.norm(u)
    a2 = 1.0 / (un @ np.linalg.solve(Jl @ Jl.T, un))
    me = 1.0 / (un @ lam_inv @ un)
    return {"q": q.tolist(), "v": v.tolist(), "a": a.tolist(), "u": u.tolist(), "gravity": gravity,
            "tau": tau.tolist(), "nle": nle.tolist(), "g": g.tolist(), "M": M.tolist(),
            "position": oMf.translation.tolist(), "rotation": oMf.rotation.tolist(), "J": J,
            "lambda_inv": lam_inv.tolist(), "tov_a2": a2, "effective_mass": me}


ROBOTS = {
    "panda": ("tests/fixtures/reference/panda_description/urdf/panda.urdf", "panda_link0", "panda_hand_tcp", 20171013),
    "ur5": ("tests/fixtures/reference/ur_description/urdf/ur5_robot.urdf", "world", "tool0", 20171014),
}


def serial_arm(name):
    path, base, tip, seed = ROBOTS[name]
    full = pin.buildModelFromUrdf(path)
    # Keep the joints between the base and the tip; lock the rest at 0.
    keep = set()
    j = full.frames[full.getFrameId(tip)].parentJoint
    while j > 0:
        keep.add(j)
        j = full.parents[j]
    lock = [j for j in range(1, full.njoints) if j not in keep]
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    names = [model.names[i] for i in range(1, model.njoints)]
    loaded = with_payload(model, tip)
    rng = np.random.default_rng(seed)
    lo = np.maximum(model.lowerPositionLimit, -np.pi)
    hi = np.minimum(model.upperPositionLimit, np.pi)
    cases = []
    for k in range(8):
        q = rng.uniform(lo, hi)
        v = rng.uniform(-1.5, 1.5, model.nv)
        a = rng.uniform(-3.0, 3.0, model.nv)
        u = rng.normal(size=6)
        gravity = k != 3
        for payload, m in [(False, model), (True, loaded)]:
            c = case(m, tip, q, v, a, u, gravity)
            c["payload"] = payload
            cases.append(c)
    out = {"generator": f"tools/pinocchio_golden.py {name}, pinocchio {pin.__version__}", "urdf": path,
           "base": base, "tip": tip, "payload": PAYLOAD, "joints": names, "cases": cases}
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


def main():
    if len(sys.argv) > 1:
        serial_arm(sys.argv[1])
        return
    full = pin.buildModelFromUrdf(REF)
    rng = np.random.default_rng(20171012)
    out = {"generator": f"tools/pinocchio_golden.py, pinocchio {pin.__version__}", "urdf": "reference baxter_description",
           "payload": PAYLOAD, "arms": {}}
    for side in ["left", "right"]:
        model = reduced(full, side)
        names = [model.names[i] for i in range(1, model.njoints)]
        assert names == [f"{side}_{j}" for j in ARM], names
        frame = f"{side}_gripper"
        loaded = with_payload(model, frame)
        cases = []
        for k in range(8):
            q = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit)
            v = rng.uniform(-1.5, 1.5, 7)
            a = rng.uniform(-3.0, 3.0, 7)
            u = rng.normal(size=6)
            gravity = k != 3
            c = case(model, frame, q, v, a, u, gravity)
            c["payload"] = False
            cases.append(c)
            c = case(loaded, frame, q, v, a, u, gravity)
            c["payload"] = True
            cases.append(c)
        out["arms"][side] = {"joints": names, "frame": frame, "cases": cases}
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


main()
