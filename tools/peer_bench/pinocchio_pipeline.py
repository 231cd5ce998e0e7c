#!/usr/bin/env python3
"""The post-grasp pipeline a researcher would script with Pinocchio's Python
bindings and NumPy, for the ratio on docs/benchmarks.md (issue 29): per
candidate, pre-grasp IK by damped least squares from the start posture, the
descent (75 waypoints) and task 1 (301 waypoints) by closed-loop IK with
Newton corrections to 1e-10 and the start posture's null-space pull weighted
by ṡ/ṡ_max, joint accelerations from J⁺(ẍ − J̇q̇), and at every task waypoint
RNEA of arm + box, CRBA, the frame Jacobian, a² and m_e along the path.
Baxter's left arm (urdf/baxter.urdf, the other joints locked at 0), the
paper's scene. One process, one core. The 92 top candidates' poses come from
postgrasp (not timed).

    pip install pin==4.1.0 ./python
    RAYON_NUM_THREADS=1 taskset -c 1 python3 tools/peer_bench/python_candidates.py --one-core
    taskset -c 1 python3 tools/peer_bench/pinocchio_pipeline.py
"""
import time

import numpy as np
import pinocchio as pin

import postgrasp

ARM = ["left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"]
START = [-0.08000397926829805, -0.9999781166910306, -1.189968899785275, 1.9400238130755056,
         0.6699952259595108, 1.030009435085784, -0.4999997247485215]
OBJECT = pin.SE3(np.eye(3), np.array([0.68, 0.46, -0.10]))
MASS, SIZE = 0.4, (0.15, 0.5, 0.2)
LEGS = [(np.array([0.0, 0.0, 0.10]), 1.5), (np.array([0.10, -0.20, 0.0]), 3.0), (np.array([0.0, 0.0, -0.10]), 1.5)]


def min_jerk(tau):
    tau = min(max(tau, 0.0), 1.0)
    return tau**3 * (10 - 15 * tau + 6 * tau**2), 30 * tau**2 * (1 - tau) ** 2, 60 * tau - 180 * tau**2 + 120 * tau**3


def model():
    full = pin.buildModelFromUrdf("urdf/baxter.urdf")
    lock = [full.getJointId(n) for n in full.names[1:] if n not in ARM]
    return pin.buildReducedModel(full, lock, pin.neutral(full))


def task_point(t):
    """Object displacement, velocity, acceleration at t of task 1."""
    start, off = 0.0, np.zeros(3)
    for i, (d, dur) in enumerate(LEGS):
        if t < start + dur or i == len(LEGS) - 1:
            s, ds, dds = min_jerk((t - start) / dur)
            return off + d * s, d * ds / dur, d * dds / dur**2, d / np.linalg.norm(d), ds / 1.875
        off, start = off + d, start + dur
    raise AssertionError


def solve(m, d, fid, q, target, iters=500, tol=1e-10):
    for _ in range(iters):
        pin.framesForwardKinematics(m, d, q)
        err = pin.log6(d.oMf[fid].inverse() * target).vector
        if np.linalg.norm(err) < tol:
            return q, True
        J = pin.computeFrameJacobian(m, d, q, fid, pin.LOCAL)
        q = q + J.T @ np.linalg.solve(J @ J.T + 1e-10 * np.eye(6), err)
    return q, False


def candidate(m, ml, fid, grasp):
    d, dl = m.createData(), ml.createData()
    grasp_pose = OBJECT * grasp
    pre = grasp_pose * pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.15]))
    q, ok = solve(m, d, fid, np.array(START), pre)
    if not ok:
        return None
    rest = np.array(START)

    def follow(times, pose_of, weight_of, metrics):
        nonlocal q
        v_prev, out = np.zeros(m.nv), []
        for k, t in enumerate(times):
            x, xd, xdd, u, w = pose_of(t)
            if k > 0:
                q = q + v_prev * (times[k] - times[k - 1])
            q, ok = solve(m, d, fid, q, x, iters=50)
            if not ok:
                return None
            J = pin.computeFrameJacobian(m, d, q, fid, pin.LOCAL_WORLD_ALIGNED)
            Jp = np.linalg.pinv(J)
            N = np.eye(m.nv) - Jp @ J
            v = Jp @ xd + N @ (w * (rest - q))
            pin.computeJointJacobiansTimeVariation(m, d, q, v)
            Jd = pin.getFrameJacobianTimeVariation(m, d, fid, pin.LOCAL_WORLD_ALIGNED)
            a = Jp @ (xdd - Jd @ v)
            if metrics:
                tau = pin.rnea(ml, dl, q, v, a)
                M = pin.crba(ml, dl, q)
                M = np.triu(M) + np.triu(M, 1).T
                Jl = pin.computeFrameJacobian(ml, dl, q, fid, pin.LOCAL_WORLD_ALIGNED)
                a2 = 1.0 / (u @ np.linalg.solve(Jl @ Jl.T, u))
                me = 1.0 / (u @ (Jl @ np.linalg.solve(M, Jl.T)) @ u)
                out.append((a2, tau @ tau, me))
            v_prev = v
        return out

    def descent(t):
        s, ds, dds = min_jerk(t / 1.5)
        dz = grasp_pose.translation - pre.translation
        x = pin.SE3(pre.rotation, pre.translation + dz * s)
        return x, np.concatenate([dz * ds / 1.5, np.zeros(3)]), np.concatenate([dz * dds / 2.25, np.zeros(3)]), None, ds / 1.875

    if follow(np.linspace(0.0, 1.5, 76), descent, None, False) is None:
        return None

    def path(t):
        off, vel, acc, u, w = task_point(t)
        x = pin.SE3(np.eye(3), off) * grasp_pose
        return x, np.concatenate([vel, np.zeros(3)]), np.concatenate([acc, np.zeros(3)]), np.concatenate([u, np.zeros(3)]), w

    vals = follow(np.linspace(0.0, 6.0, 301), path, None, True)
    if vals is None:
        return None
    s = np.linspace(0.0, 1.0, len(vals))
    return [np.trapezoid([x[i] for x in vals], s) for i in range(3)]


def main():
    m = model()
    fid = m.getFrameId("left_gripper")
    ml = m.copy()
    f = ml.frames[fid]
    sx, sy, sz = SIZE
    inertia = pin.Inertia(MASS, np.zeros(3), np.diag([sy**2 + sz**2, sx**2 + sz**2, sx**2 + sy**2]) * MASS / 12)
    scene, task = postgrasp.Scene.paper(), postgrasp.Task.paper(1)
    dense = postgrasp.pareto(scene, task, "dense")
    top = [c for c in dense["candidates"] if c["label"].startswith("top close-x")]
    grasps = []
    for c in top:
        qx, qy, qz, qw = c["quaternion_in_object"]
        grasps.append(pin.SE3(pin.Quaternion(qw, qx, qy, qz).matrix(), np.array(c["position_in_object"])))
    # The box hangs in the tool frame at X_tool_obj = X_obj_grasp⁻¹ (per grasp: one loaded model each).
    models = []
    for g in grasps:
        mg = ml.copy()
        mg.appendBodyToJoint(f.parentJoint, inertia, f.placement * g.inverse())
        models.append(mg)
    n = min(len(grasps), int(__import__("os").environ.get("PEER_CANDIDATES", "20")))
    t0 = time.perf_counter()
    results = [candidate(m, models[i], fid, grasps[i]) for i in range(n)]
    dt = time.perf_counter() - t0
    done = [(i, r) for i, r in enumerate(results) if r is not None]
    print(f"Pinocchio {pin.__version__} + NumPy pipeline: {n} candidates ({len(done)} evaluated) in {dt:.2f} s, {n / dt:.2f} per s, one core")
    # The same work: its integrals against postgrasp's (the IK differs in detail, not in the path).
    worst = [max(abs(r[k] - top[i][key]) / abs(top[i][key]) for i, r in done) for k, key in enumerate(["h_tov", "h_tme", "h_tem"])]
    print("largest relative difference from postgrasp: H_TOV %.1e, H_TME %.1e, H_TEM %.1e" % tuple(worst))


if __name__ == "__main__":
    main()
