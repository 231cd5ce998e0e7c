#!/usr/bin/env python3
"""Golden values for postgrasp's analytic core from an independent implementation.

Pinocchio (PyPI package `pin`, tested with 4.1.0) loads Rethink's reference URDF
(../shared/reference/baxter_description/urdf/baxter.urdf, not postgrasp's own
file), locks every joint but one arm's seven at 0, and evaluates random states
within the joint limits. Written once and committed as
tests/fixtures/pinocchio_baxter.json; CI does not need Pinocchio.

    pip install pin==4.1.0
    python3 tools/pinocchio_golden.py > tests/fixtures/pinocchio_baxter.json
"""
import json
import sys

import numpy as np
import pinocchio as pin

REF = "../shared/reference/baxter_description/urdf/baxter.urdf"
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


def main():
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
