#!/usr/bin/env python3
"""Write postgrasp's own urdf/ur5.urdf: the Universal Robots UR5, with a
massless tool frame `gripper_tcp` for a parallel gripper.

The kinematic and inertial parameters below (joint origins, axes and limits;
link masses, centres of mass and inertias; the `base`, `tool0` and `ee_link`
frames) are facts published by Universal Robots / ROS-Industrial in
ur_description (BSD; the redistribution used is example-robot-data 6.0.0, in
tests/fixtures/reference/ur_description/, see its NOTICE.md). The structure of this
file and its primitive geometry (a cylinder along each link and a housing at
each joint) are postgrasp's, so no meshes are needed.

`gripper_tcp` is postgrasp's: the grasp frame of a Robotiq 2F-85 on the
flange, 0.15 m along tool0's z (an assumed TCP between the finger pads; the
scene states the gripper's stroke). It is massless, so the arm's dynamics are
the maker's; the gripper's own mass (0.925 kg) is not modelled.

Run from the repository root:  python3 tools/gen_ur5_urdf.py > urdf/ur5.urdf
The output is deterministic; CI does not run this script, it checks its product
against the reference (tests/robots.rs).
"""
from urdf_writer import box, housing, inertial, joint, link, massless, materials, segment

HALF_PI = 1.57079632679
PI = 3.14159265359
TWO_PI = 6.28318530718

# Links: name -> (inertial xyz, mass, (ixx ixy ixz iyy iyz izz)); every inertial rpy is 0.
LINKS = [
    ("base_link", (0.0, 0.0, 0.0), 4.0, (0.00443333156, 0.0, 0.0, 0.00443333156, 0.0, 0.0072)),
    ("shoulder_link", (0.0, 0.0, 0.0), 3.7, (0.010267495893, 0.0, 0.0, 0.010267495893, 0.0, 0.00666)),
    ("upper_arm_link", (0.0, 0.0, 0.28), 8.393, (0.22689067591, 0.0, 0.0, 0.22689067591, 0.0, 0.0151074)),
    ("forearm_link", (0.0, 0.0, 0.25), 2.275, (0.049443313556, 0.0, 0.0, 0.049443313556, 0.0, 0.004095)),
    ("wrist_1_link", (0.0, 0.0, 0.0), 1.219, (0.111172755531, 0.0, 0.0, 0.111172755531, 0.0, 0.21942)),
    ("wrist_2_link", (0.0, 0.0, 0.0), 1.219, (0.111172755531, 0.0, 0.0, 0.111172755531, 0.0, 0.21942)),
    ("wrist_3_link", (0.0, 0.0, 0.0), 0.1879, (0.0171364731454, 0.0, 0.0, 0.0171364731454, 0.0, 0.033822)),
]

# Arm joints: (name, parent, child, xyz, rpy, axis, (effort, lower, upper, velocity)); damping 0.
ARM_JOINTS = [
    ("shoulder_pan_joint", "base_link", "shoulder_link", (0.0, 0.0, 0.089159), (0.0, 0.0, 0.0), (0, 0, 1),
     (150.0, -TWO_PI, TWO_PI, 3.15)),
    ("shoulder_lift_joint", "shoulder_link", "upper_arm_link", (0.0, 0.13585, 0.0), (0.0, HALF_PI, 0.0), (0, 1, 0),
     (150.0, -TWO_PI, TWO_PI, 3.15)),
    ("elbow_joint", "upper_arm_link", "forearm_link", (0.0, -0.1197, 0.425), (0.0, 0.0, 0.0), (0, 1, 0),
     (150.0, -PI, PI, 3.15)),
    ("wrist_1_joint", "forearm_link", "wrist_1_link", (0.0, 0.0, 0.39225), (0.0, HALF_PI, 0.0), (0, 1, 0),
     (28.0, -TWO_PI, TWO_PI, 3.2)),
    ("wrist_2_joint", "wrist_1_link", "wrist_2_link", (0.0, 0.093, 0.0), (0.0, 0.0, 0.0), (0, 0, 1),
     (28.0, -TWO_PI, TWO_PI, 3.2)),
    ("wrist_3_joint", "wrist_2_link", "wrist_3_link", (0.0, 0.0, 0.09465), (0.0, 0.0, 0.0), (0, 1, 0),
     (28.0, -TWO_PI, TWO_PI, 3.2)),
]
EE = ((0.0, 0.0823, 0.0), (0.0, 0.0, HALF_PI))         # wrist_3_link -> ee_link
TOOL0 = ((0, 0.0823, 0), (-HALF_PI, 0, 0))             # wrist_3_link -> tool0
BASE = ((0, 0, 0), (0, 0, -PI))                        # base_link -> base (ROS base_link to UR 'Base')
TCP = 0.15                                             # tool0 -> gripper_tcp along z (postgrasp's assumption)


def main():
    out = ['<?xml version="1.0"?>',
           "<!-- postgrasp's Universal Robots UR5, written by tools/gen_ur5_urdf.py from the parameters of",
           "     ur_description (BSD). Primitive geometry only; gripper_tcp is postgrasp's massless tool frame. -->",
           '<robot name="ur5">']
    out.append(materials([("blue", (0.35, 0.5, 0.75, 1)), ("grey", (0.6, 0.6, 0.62, 1))]).rstrip("\n"))
    out.append(link("world", "").rstrip("\n").replace('<link name="world">\n  </link>', '<link name="world"/>'))
    out.append(joint("world_joint", "fixed", "world", "base_link", (0, 0, 0), (0, 0, 0)).rstrip("\n"))
    offsets = {j[1]: j[3] for j in ARM_JOINTS}
    offsets["wrist_3_link"] = TOOL0[0]
    axes = {j[2]: j[5] for j in ARM_JOINTS}
    for name, xyz, mass, inertia in LINKS:
        prims = [housing(axes.get(name, (0, 0, 1)), 0.06, 0.12)]
        to = offsets.get(name)
        if to and any(abs(c) > 1e-9 for c in to):
            prims.append(segment(to, 0.05 if name in ("upper_arm_link", "forearm_link") else 0.045))
        out.append(link(name, inertial(xyz, (0, 0, 0), mass, inertia), prims, "blue").rstrip("\n"))
    for name, parent, child, xyz, rpy, axis, limit in ARM_JOINTS:
        out.append(joint(name, "revolute", parent, child, xyz, rpy, axis, limit, 0.0).rstrip("\n"))
    ee_box = [((-0.01, 0, 0), (0, 0, 0), box((0.01, 0.01, 0.01)))]
    out.append(link("ee_link", massless(), ee_box, "grey").rstrip("\n"))
    out.append(joint("ee_fixed_joint", "fixed", "wrist_3_link", "ee_link", *EE).rstrip("\n"))
    out.append(link("base", massless()).rstrip("\n"))
    out.append(joint("base_link-base_fixed_joint", "fixed", "base_link", "base", *BASE).rstrip("\n"))
    out.append(link("tool0", massless()).rstrip("\n"))
    out.append(joint("wrist_3_link-tool0_fixed_joint", "fixed", "wrist_3_link", "tool0", *TOOL0).rstrip("\n"))
    # The gripper drawn as a body between the flange and the pads (visual only: the link is massless).
    gripper = [((0, 0, -TCP / 2 - 0.01), (0, 0, 0), box((0.075, 0.1, TCP - 0.02)))]
    out.append(link("gripper_tcp", massless(), gripper, "grey").rstrip("\n"))
    out.append(joint("gripper_tcp_joint", "fixed", "tool0", "gripper_tcp", (0, 0, TCP), (0, 0, 0)).rstrip("\n"))
    out.append("</robot>")
    print("\n".join(out))


main()
