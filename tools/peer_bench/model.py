#!/usr/bin/env python3
"""The peer benchmarks' robot: Baxter's left arm from urdf/baxter.urdf, every other joint
locked at 0 (as postgrasp's Chain locks them), the 0.4 kg 0.15 x 0.5 x 0.2 m box fixed
to left_gripper with its centre 0.05 m along the tool z (benches/dynamics.rs), by
Pinocchio. Writes the MJCF MuJoCo loads (arm bodies with inertias and hinges, no arm
geoms; the held box as a welded body without contacts; the table as a static box),
the same scene as benches/simulation.rs. Usage: model.py URDF OUT.xml"""
import sys

import numpy as np
import pinocchio as pin

ARM = ["left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"]


def reduced(urdf):
    full = pin.buildModelFromUrdf(urdf)
    lock = [full.getJointId(n) for n in full.names[1:] if n not in ARM]
    return pin.buildReducedModel(full, lock, pin.neutral(full))


def axis_of(joint):
    short = joint.shortname()
    if short.endswith("RX"):
        return np.array([1.0, 0.0, 0.0])
    if short.endswith("RY"):
        return np.array([0.0, 1.0, 0.0])
    if short.endswith("RZ"):
        return np.array([0.0, 0.0, 1.0])
    return np.array(joint.extract().axis).ravel()


def fmt(v):
    return " ".join(repr(float(x)) for x in np.ravel(v))


def mjcf(model):
    tool = model.frames[model.getFrameId("left_gripper")]
    wrist = tool.parentJoint
    body_from_tool = tool.placement
    box = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.05]))
    body_from_box = body_from_tool * box
    out = ['<mujoco model="baxter_left_arm">',
           '  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler" solver="Newton" iterations="100" tolerance="1e-8"/>',
           '  <worldbody>',
           '    <geom name="table" type="box" size="0.3 0.7 0.025" pos="0.75 0.25 -0.225"/>']
    depth = 0
    for j in range(1, model.njoints):
        placement = model.jointPlacements[j]
        inertia = model.inertias[j]
        q = pin.Quaternion(placement.rotation)
        ind = "    " + "  " * depth
        out.append(f'{ind}<body name="{model.names[j]}" pos="{fmt(placement.translation)}" quat="{fmt([q.w, q.x, q.y, q.z])}">')
        I = inertia.inertia
        out.append(f'{ind}  <inertial pos="{fmt(inertia.lever)}" mass="{float(inertia.mass)!r}" fullinertia="{fmt([I[0,0], I[1,1], I[2,2], I[0,1], I[0,2], I[1,2]])}"/>')
        out.append(f'{ind}  <joint name="{model.names[j]}" type="hinge" axis="{fmt(axis_of(model.joints[j]))}" damping="0" armature="0"/>')
        if j == wrist:
            qb = pin.Quaternion(body_from_box.rotation)
            out.append(f'{ind}  <body name="object" pos="{fmt(body_from_box.translation)}" quat="{fmt([qb.w, qb.x, qb.y, qb.z])}">')
            out.append(f'{ind}    <geom type="box" size="0.075 0.25 0.1" mass="0.4" contype="0" conaffinity="0"/>')
            out.append(f'{ind}  </body>')
        depth += 1
    for d in range(depth, 0, -1):
        out.append("    " + "  " * (d - 1) + "</body>")
    out += ["  </worldbody>", "</mujoco>"]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    model = reduced(sys.argv[1])
    assert [model.names[j] for j in range(1, model.njoints)] == ARM, list(model.names)
    open(sys.argv[2], "w").write(mjcf(model))
