#!/usr/bin/env python3
"""Write postgrasp's own urdf/panda.urdf: the Franka Emika Panda with the Franka Hand.

The kinematic and inertial parameters below (joint origins, axes, limits and
damping; link masses, centres of mass and inertias) are facts published by
Franka Emika in franka_description (Apache-2.0; the redistribution used is
example-robot-data 6.0.0, in tests/fixtures/reference/panda_description/, see its
LICENSE and NOTICE.md). The structure of this file and its primitive geometry
(a cylinder along each link, a housing at each joint, boxes for the hand, and
for the fingers the maker's own collision boxes) are postgrasp's, so no meshes
are needed. Names follow the maker's, so scenes and joint states carry over.

Run from the repository root:  python3 tools/gen_panda_urdf.py > urdf/panda.urdf
The output is deterministic; CI does not run this script, it checks its product
against the reference (tests/robots.rs).
"""
import math

from urdf_writer import box, housing, inertial, joint, link, massless, materials, segment

HALF_PI = math.pi / 2

# Links: name -> (inertial xyz, mass, (ixx ixy ixz iyy iyz izz)); every inertial rpy is 0.
LINKS = [
    ("panda_link0", (-0.041018, -0.00014, 0.049974), 0.629769, (0.00315, 8.2904e-07, 0.00015, 0.00388, 8.2299e-06, 0.004285)),
    ("panda_link1", (0.003875, 0.002081, -0.04762), 4.970684, (0.70337, -0.000139, 0.006772, 0.70661, 0.019169, 0.009117)),
    ("panda_link2", (-0.003141, -0.02872, 0.003495), 0.646926, (0.007962, -0.003925, 0.010254, 0.02811, 0.000704, 0.025995)),
    ("panda_link3", (2.7518e-02, 3.9252e-02, -6.6502e-02), 3.228604, (0.037242, -0.004761, -0.011396, 0.036155, -0.012805, 0.01083)),
    ("panda_link4", (-5.317e-02, 1.04419e-01, 2.7454e-02), 3.587895, (0.025853, 0.007796, -0.001332, 0.019552, 0.008641, 0.028323)),
    ("panda_link5", (-1.1953e-02, 4.1065e-02, -3.8437e-02), 1.225946, (0.035549, -0.002117, -0.004037, 0.029474, 0.000229, 0.008627)),
    ("panda_link6", (6.0149e-02, -1.4117e-02, -1.0517e-02), 1.666555, (0.001964, 0.000109, -0.001158, 0.004354, 0.000341, 0.005433)),
    ("panda_link7", (1.0517e-02, -4.252e-03, 6.1597e-02), 0.735522, (0.012516, -0.000428, -0.001196, 0.010027, -0.000741, 0.004815)),
]
HAND = ((-0.01, 0, 0.03), 0.73, (0.001, 0, 0, 0.0025, 0, 0.0017))
FINGER = ((0, 0, 0), 0.015, (2.3749999999999997e-06, 0, 0, 2.3749999999999997e-06, 0, 7.5e-07))

# Arm joints: (name, parent, child, xyz, rpy, (effort, lower, upper, velocity)); axes are z, damping 0.003.
ARM_JOINTS = [
    ("panda_joint1", "panda_link0", "panda_link1", (0, 0, 0.333), (0, 0, 0), (87.0, -2.8973, 2.8973, 2.175)),
    ("panda_joint2", "panda_link1", "panda_link2", (0, 0, 0), (-HALF_PI, 0, 0), (87.0, -1.7628, 1.7628, 2.175)),
    ("panda_joint3", "panda_link2", "panda_link3", (0, -0.316, 0), (HALF_PI, 0, 0), (87.0, -2.8973, 2.8973, 2.175)),
    ("panda_joint4", "panda_link3", "panda_link4", (0.0825, 0, 0), (HALF_PI, 0, 0), (87.0, -3.0718, -0.0698, 2.175)),
    ("panda_joint5", "panda_link4", "panda_link5", (-0.0825, 0.384, 0), (-HALF_PI, 0, 0), (12.0, -2.8973, 2.8973, 2.61)),
    ("panda_joint6", "panda_link5", "panda_link6", (0, 0, 0), (HALF_PI, 0, 0), (12.0, -0.0175, 3.7525, 2.61)),
    ("panda_joint7", "panda_link6", "panda_link7", (0.088, 0, 0), (HALF_PI, 0, 0), (12.0, -2.8973, 2.8973, 2.61)),
]
ARM_DAMPING = 0.003
FLANGE = (0, 0, 0.107)           # panda_link7 -> panda_link8
HAND_YAW = -0.7853981633974483   # panda_link8 -> panda_hand
TCP = (0, 0, 0.1034)             # panda_hand -> panda_hand_tcp: between the finger pads
FINGER_ORIGIN = (0, 0, 0.0584)   # panda_hand -> each finger
FINGER_LIMIT = (100, 0.0, 0.04, 0.2)
FINGER_DAMPING = 0.3
# The maker's collision boxes of the left finger (xyz, rpy, size); the right finger is its mirror.
FINGER_BOXES = [
    ((0, 18.5e-3, 11e-3), (0, 0, 0), (22e-3, 15e-3, 20e-3)),
    ((0, 6.8e-3, 2.2e-3), (0, 0, 0), (22e-3, 8.8e-3, 3.8e-3)),
    ((0, 15.9e-3, 28.35e-3), (0.5235987755982988, 0, 0), (17.5e-3, 7e-3, 23.5e-3)),
    ((0, 7.58e-3, 45.25e-3), (0, 0, 0), (17.5e-3, 15.2e-3, 18.5e-3)),
]


def main():
    out = ['<?xml version="1.0"?>',
           "<!-- postgrasp's Franka Emika Panda with the Franka Hand, written by tools/gen_panda_urdf.py from the",
           "     parameters of franka_description (Apache-2.0). Primitive geometry only. -->",
           '<robot name="panda">']
    out.append(materials([("white", (0.95, 0.95, 0.95, 1)), ("dark", (0.25, 0.25, 0.27, 1))]).rstrip("\n"))
    offsets = {j[1]: j[3] for j in ARM_JOINTS}
    offsets["panda_link7"] = FLANGE
    for name, xyz, mass, inertia in LINKS:
        prims = [housing((0, 0, 1), 0.06 if name < "panda_link5" else 0.045, 0.12)]
        to = offsets.get(name)
        if to and any(abs(c) > 1e-9 for c in to):
            prims.append(segment(to, 0.055 if name < "panda_link5" else 0.04))
        out.append(link(name, inertial(xyz, (0, 0, 0), mass, inertia), prims, "white").rstrip("\n"))
    for name, parent, child, xyz, rpy, limit in ARM_JOINTS:
        out.append(joint(name, "revolute", parent, child, xyz, rpy, (0, 0, 1), limit, ARM_DAMPING).rstrip("\n"))
    out.append(link("panda_link8", massless()).rstrip("\n"))
    out.append(joint("panda_joint8", "fixed", "panda_link7", "panda_link8", FLANGE, (0, 0, 0)).rstrip("\n"))
    hand_prims = [((0, 0, 0.03), (0, 0, 0), box((0.06, 0.2, 0.065)))]
    out.append(link("panda_hand", inertial(*HAND[:1], (0, 0, 0), *HAND[1:]), hand_prims, "white").rstrip("\n"))
    out.append(joint("panda_hand_joint", "fixed", "panda_link8", "panda_hand", (0, 0, 0), (0, 0, HAND_YAW)).rstrip("\n"))
    out.append(link("panda_hand_tcp", massless()).rstrip("\n"))
    out.append(joint("panda_hand_tcp_joint", "fixed", "panda_hand", "panda_hand_tcp", TCP, (0, 0, 0)).rstrip("\n"))
    for side, sign in [("left", 1), ("right", -1)]:
        prims = [((x, sign * y, z), (sign * r, p, w), box(size)) for (x, y, z), (r, p, w), size in FINGER_BOXES]
        out.append(link(f"panda_{side}finger", inertial(*FINGER[:1], (0, 0, 0), *FINGER[1:]), prims, "dark").rstrip("\n"))
    out.append(joint("panda_finger_joint1", "prismatic", "panda_hand", "panda_leftfinger", FINGER_ORIGIN, (0, 0, 0),
                     (0, 1, 0), FINGER_LIMIT, FINGER_DAMPING).rstrip("\n"))
    out.append(joint("panda_finger_joint2", "prismatic", "panda_hand", "panda_rightfinger", FINGER_ORIGIN, (0, 0, 0),
                     (0, -1, 0), FINGER_LIMIT, FINGER_DAMPING, mimic="panda_finger_joint1").rstrip("\n"))
    out.append("</robot>")
    print("\n".join(out))


main()
