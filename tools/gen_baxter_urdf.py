#!/usr/bin/env python3
"""Write postgrasp's own urdf/baxter.urdf.

The kinematic and inertial parameters below are facts published by Rethink
Robotics in their Baxter description (BSD licence; the redistribution used is
example-robot-data 6.0.0, in tests/fixtures/reference/baxter_description/).  The
structure, names and primitive geometry are postgrasp's: visuals and collisions
are cylinders and boxes sized from the reference's collision primitives, so no
meshes are needed.

Run from the repository root:  python3 tools/gen_baxter_urdf.py > urdf/baxter.urdf
The output is deterministic; CI does not run this script, it checks its product
against the reference (tests/reference_urdf.rs).
"""

HALF_PI = "1.57079632679"
PI = "3.14159265359"

# Dummy inertial Rethink uses for frames that carry no hardware.
DUMMY = ("0 0 0", "0 0 0", "0.0001", ("1e-08", "0", "0", "1e-08", "0", "1e-08"))

# Arm links: name suffix -> (inertial origin xyz, rpy, mass, (ixx ixy ixz iyy iyz izz)),
# and the collision primitive (origin xyz, kind, dims) used for visual and collision.
ARM_LINKS = [
    ("upper_shoulder", ("0.01783 0.00086 0.19127", "0 0 0", "5.70044",
      ("0.04709102262", "0.00012787556", "0.00614870039", "0.03766976455", "0.00078086899", "0.03595988478")),
     ("0 0 0.1361", "cylinder", (0.2722, 0.06))),
    ("lower_shoulder", ("0.06845 0.00269 -0.00529", "0 0 0", "3.22698",
      ("0.01175209419", "-0.00030096398", "0.00207675762", "0.0278859752", "-0.00018821993", "0.02078749298")),
     ("0 0 0", "cylinder", (0.12, 0.06))),
    ("upper_elbow", ("-0.00276 0.00132 0.18086", "0 0 0", "4.31272",
      ("0.02661733557", "0.00029270634", "0.00392189887", "0.02844355207", "0.0010838933", "0.01248008322")),
     ("0 0 -0.0535", "cylinder", (0.107, 0.06))),
    ("upper_elbow_visual", DUMMY, ("0 0 0.1365", "cylinder", (0.273, 0.06))),
    ("lower_elbow", ("0.02611 0.00159 -0.01117", "0 0 0", "2.07206",
      ("0.00711582686", "0.00036036173", "0.0007459496", "0.01318227876", "-0.00019663418", "0.00926852064")),
     ("0 0 0", "cylinder", (0.10, 0.06))),
    ("upper_forearm", ("-0.00168 0.0046 0.13952", "0 0 0", "2.24665",
      ("0.01667742825", "0.00018403705", "0.00018657629", "0.01675457264", "-0.00064732352", "0.0037463115")),
     ("0 0 -0.044", "cylinder", (0.088, 0.06))),
    ("upper_forearm_visual", DUMMY, ("0 0 0.136", "cylinder", (0.272, 0.06))),
    ("arm_itb", DUMMY, None),
    ("lower_forearm", ("0.06041 0.00697 0.006", "0 0 0", "1.60979",
      ("0.00387607152", "-0.00044384784", "-0.00021115038", "0.00700537914", "0.00015348067", "0.0055275524")),
     ("0 0 0", "cylinder", (0.10, 0.06))),
    ("wrist", ("0.00198 0.00125 0.01855", "0 0 0", "0.35093",
      ("0.00025289155", "0.00000575311", "-0.00000159345", "0.0002688601", "-0.00000519818", "0.0003074118")),
     ("0 0 0", "cylinder", (0.165, 0.06))),
    ("hand", ("0.01093 0.00042 -0.01532", "0 0 0", "0.19125",
      ("0.00017588", "0.00000147073", "0.0000243633", "0.00021166377", "0.00000172689", "0.00023745397")),
     ("0 0 -0.0232", "cylinder", (0.0464, 0.04))),
    ("hand_camera", DUMMY, None),
    ("hand_camera_axis", DUMMY, None),
    ("hand_range", DUMMY, None),
    ("hand_accelerometer", DUMMY, None),
]

# Arm joints: (name suffix, type, parent suffix, child suffix, xyz, rpy, limits(effort lower upper velocity) or None)
R7 = ("50.0", "-1.70167993878", "1.70167993878", "1.5")
ARM_JOINTS = [
    ("s0", "revolute", "arm_mount", "upper_shoulder", "0.055695 0 0.011038", "0 0 0", R7),
    ("s1", "revolute", "upper_shoulder", "lower_shoulder", "0.069 0 0.27035", f"-{HALF_PI} 0 0",
     ("50.0", "-2.147", "1.047", "1.5")),
    ("e0", "revolute", "lower_shoulder", "upper_elbow", "0.102 0 0", f"{HALF_PI} 0 {HALF_PI}",
     ("50.0", "-3.05417993878", "3.05417993878", "1.5")),
    ("e0_fixed", "fixed", "lower_shoulder", "upper_elbow_visual", "0.107 0 0", f"{HALF_PI} 0 {HALF_PI}", None),
    ("e1", "revolute", "upper_elbow", "lower_elbow", "0.069 0 0.26242", f"-{HALF_PI} -{HALF_PI} 0",
     ("50.0", "-0.05", "2.618", "1.5")),
    ("w0", "revolute", "lower_elbow", "upper_forearm", "0.10359 0 0", f"{HALF_PI} 0 {HALF_PI}",
     ("15.0", "-3.059", "3.059", "4.0")),
    ("w0_fixed", "fixed", "lower_elbow", "upper_forearm_visual", "0.088 0 0", f"{HALF_PI} 0 {HALF_PI}", None),
    ("w0_to_itb_fixed", "fixed", "upper_forearm", "arm_itb", "-0.0565 0 0.12", f"-{HALF_PI} 0 {HALF_PI}", None),
    ("w1", "revolute", "upper_forearm", "lower_forearm", "0.01 0 0.2707", f"-{HALF_PI} -{HALF_PI} 0",
     ("15.0", f"-{HALF_PI}", "2.094", "4.0")),
    ("w2", "revolute", "lower_forearm", "wrist", "0.115975 0 0", f"{HALF_PI} 0 {HALF_PI}",
     ("15.0", "-3.059", "3.059", "4.0")),
    ("hand_joint", "fixed", "wrist", "hand", "0 0 0.11355", "0 0 0", None),
    ("hand_camera_joint", "fixed", "hand", "hand_camera", "0.03825 0.012 0.015355", "0 0 -1.57079633", None),
    ("hand_camera_axis_joint", "fixed", "hand", "hand_camera_axis", "0.03825 0.012 0.015355", "0 0 0", None),
    ("hand_range_joint", "fixed", "hand", "hand_range", "0.032 -0.020245 0.0288", f"0 -{HALF_PI} -{HALF_PI}", None),
    ("hand_accelerometer_joint", "fixed", "hand", "hand_accelerometer", "0.00198 0.000133 -0.0146", "0 0 0", None),
]
JOINT_DAMPING = "0.7"

MOUNTS = {"left": ("0.024645 0.219645 0.118588", "0 0 0.7854"),
          "right": ("0.024645 -0.219645 0.118588", "0 0 -0.7854")}

out = []
w = out.append


def inertial(xyz, rpy, mass, i):
    w(f'    <inertial>\n      <origin xyz="{xyz}" rpy="{rpy}"/>\n      <mass value="{mass}"/>')
    w(f'      <inertia ixx="{i[0]}" ixy="{i[1]}" ixz="{i[2]}" iyy="{i[3]}" iyz="{i[4]}" izz="{i[5]}"/>\n    </inertial>')


def geometry(kind, dims):
    if kind == "cylinder":
        return f'<cylinder length="{dims[0]}" radius="{dims[1]}"/>'
    return f'<box size="{dims[0]} {dims[1]} {dims[2]}"/>'


def shapes(prims, colour):
    """prims: list of (xyz, rpy, kind, dims). Each becomes a visual and a collision."""
    for xyz, rpy, kind, dims in prims:
        g = geometry(kind, dims)
        w(f'    <visual>\n      <origin xyz="{xyz}" rpy="{rpy}"/>\n      <geometry>{g}</geometry>\n'
          f'      <material name="{colour}"/>\n    </visual>')
    for xyz, rpy, kind, dims in prims:
        g = geometry(kind, dims)
        w(f'    <collision>\n      <origin xyz="{xyz}" rpy="{rpy}"/>\n      <geometry>{g}</geometry>\n    </collision>')


def link(name, inert, prims=(), colour="grey"):
    w(f'  <link name="{name}">')
    shapes(prims, colour)
    if inert is not None:
        inertial(*inert)
    w('  </link>')


def joint(name, kind, parent, child, xyz, rpy, axis=None, limits=None, damping=None, mimic=None):
    w(f'  <joint name="{name}" type="{kind}">\n    <origin xyz="{xyz}" rpy="{rpy}"/>')
    w(f'    <parent link="{parent}"/>\n    <child link="{child}"/>')
    if axis:
        w(f'    <axis xyz="{axis}"/>')
    if limits:
        w(f'    <limit effort="{limits[0]}" lower="{limits[1]}" upper="{limits[2]}" velocity="{limits[3]}"/>')
    if mimic:
        w(f'    <mimic joint="{mimic[0]}" multiplier="{mimic[1]}"/>')
    if damping:
        w(f'    <dynamics damping="{damping}" friction="0.0"/>')
    w('  </joint>')


def arm(side):
    p = side + "_"
    link(p + "arm_mount", DUMMY)
    for suffix, inert, prim in ARM_LINKS:
        prims = [(prim[0], "0 0 0", prim[1], prim[2])] if prim else []
        link(p + suffix, inert, prims, "darkred" if "shoulder" in suffix or "elbow" in suffix else "grey")
    xyz, rpy = MOUNTS[side]
    joint(p + "torso_arm_mount", "fixed", "torso", p + "arm_mount", xyz, rpy)
    for suffix, kind, parent, child, xyz, rpy, lim in ARM_JOINTS:
        name = p + suffix
        if kind == "revolute":
            joint(name, kind, p + parent, p + child, xyz, rpy, "0 0 1", lim, JOINT_DAMPING)
        else:
            joint(name, kind, p + parent, p + child, xyz, rpy)


def gripper(side):
    p, s = side + "_", side[0]
    base = p + "gripper_base"
    w(f'  <!-- {side} electric gripper. Each finger link and finger tip carries 0.01 kg m^2 about every axis:\n'
      '       unphysical for a 10-20 g part, but it is the published model and it dominates the w2 inertia;\n'
      '       postgrasp keeps it so its numbers match the published model (and the paper\'s PyKDL/Gazebo runs). -->')
    link(base, ("0 0 0", f"-{HALF_PI} {PI} 0", "0.3", ("2e-08", "0", "0", "3e-08", "0", "2e-08")),
         [("0 0 0", f"-{HALF_PI} {PI} 0", "cylinder", (0.1, 0.029))], "grey")
    for finger, sign, yaw in (("l", 1, f"-{PI}"), ("r", -1, "0")):
        f = f"{s}_gripper_{finger}_finger"
        fy = 0.01725 * sign
        link(f, ("0 0 0", f"0 0 {yaw}", "0.02", ("0.01", "0", "0", "0.01", "0", "0.01")),
             [(f"0 {fy:.5f} 0.0615", "0 0 0", "box", (0.01, 0.0135, 0.1127)),
              (f"{-0.005 * sign:.3f} {-0.003 * sign:.3f} 0.0083", "0 0 0", "box", (0.01, 0.05, 0.017))], "black")
        link(f + "_tip", ("0 0 0", f"0 0 {yaw.lstrip('-')}", "0.01", ("0.01", "0", "0", "0.01", "0", "0.01")),
             [(f"0 {-0.0045 * sign:.4f} -0.015", "0 0 0", "box", (0.042, 0.0065, 0.037))], "black")
        joint(f + "_tip_joint", "fixed", f, f + "_tip", f"0.0 {fy:.5f} 0.1127", "0 0 0")
    joint(p + "gripper_base_joint", "fixed", p + "hand", base, "0 0 0.025", "0 0 0")
    # The tool frame: Rethink's endpoint, 0.1327 m beyond the gripper base.
    joint(p + "endpoint", "fixed", base, p + "gripper", "0 0 0.1327", "0 0 0")
    link(p + "gripper", ("0 0 0", "0 0 0", "0.0001", ("0", "0", "0", "0", "0", "0")))
    lf, rf = f"{s}_gripper_l_finger", f"{s}_gripper_r_finger"
    joint(lf + "_joint", "prismatic", base, lf, "0.0 -0.0015 0.02", "0 0 0", "0 1 0",
          ("20.0", "0.0", "0.020833", "5.0"), JOINT_DAMPING)
    joint(rf + "_joint", "prismatic", base, rf, "0.0 0.0015 0.02", "0 0 0", "0 1 0",
          ("20.0", "-0.020833", "0.0", "5.0"), JOINT_DAMPING, (lf + "_joint", "-1.0"))


w('<?xml version="1.0"?>')
w('<!-- postgrasp\'s Baxter with electric grippers, generated by tools/gen_baxter_urdf.py.\n'
  '     Kinematic, inertial, limit and damping parameters: Rethink Robotics\' baxter_description (BSD licence),\n'
  '     as redistributed by example-robot-data 6.0.0. Geometry: primitives sized from its collision shapes.\n'
  '     Left out (not on either arm, no effect on arm dynamics): head and head_pan, screen, display, sonar ring,\n'
  '     head camera, the head collision spheres and the torso ITB frames.\n'
  '     Link names follow Rethink\'s baxter_description (left_hand, left_gripper_base, left_gripper); the\n'
  '     example-robot-data file calls the first two left_hand_link and left_gripper_base_link. -->')
w('<robot name="baxter">')
w('  <material name="grey"><color rgba="0.55 0.55 0.58 1"/></material>')
w('  <material name="darkred"><color rgba="0.5 0.1 0.1 1"/></material>')
w('  <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>')
w('  <link name="base"/>')
link("torso", ("0 0 0", "0 0 0", "35.336455", ("1.849155", "-0.000354", "-0.154188", "1.662671", "0.003292", "0.802239")),
     [("-0.06 0 0.3", "0 0 0", "box", (0.28, 0.36, 0.64))], "darkred")
link("pedestal", ("0 0 0", "0 0 0", "60.86397744", ("5.0635929", "0.00103417", "0.80199628", "6.08689388", "0.00105311", "4.96191932")),
     [("-0.06 0 -0.48", "0 0 0", "cylinder", (0.9, 0.25))], "grey")
joint("torso_t0", "fixed", "base", "torso", "0 0 0", "0 0 0")
joint("pedestal_fixed", "fixed", "torso", "pedestal", "0 0 0", "0 0 0")
for side in ("left", "right"):
    arm(side)
    gripper(side)
w('</robot>')
print("\n".join(out))
