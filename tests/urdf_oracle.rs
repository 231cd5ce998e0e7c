//! postgrasp's URDF reader (roxmltree, linear time) against urdf-rs, the
//! library it replaced: the makers' URDFs of Baxter, the Panda and the UR5 as
//! published, postgrasp's own URDFs and generated trees read alike, element by
//! element (names, joint types, origins, axes, limits, mimic, damping, masses,
//! inertias, visual and collision geometry).

mod common;

#[path = "common/urdf_gen.rs"]
mod urdf_gen;

use nalgebra::{Matrix3, Vector3};
use postgrasp::model::{Geometry, JointKind, RobotTree};
use postgrasp::spatial::{pose_from_xyz_rpy, SpatialInertia};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

fn same_pose(ours: &postgrasp::spatial::Pose, o: &urdf_rs::Pose) -> bool {
    let theirs = pose_from_xyz_rpy(o.xyz.0, o.rpy.0);
    (ours.to_homogeneous() - theirs.to_homogeneous()).amax() <= 1e-12
}

fn compare(text: &str, what: &str) {
    let ours = RobotTree::from_urdf_str(text, what).unwrap_or_else(|e| panic!("{what}: {e}"));
    let theirs = urdf_rs::read_from_string(text).unwrap_or_else(|e| panic!("{what}: urdf-rs: {e}"));
    assert_eq!(ours.name, theirs.name, "{what}");
    assert_eq!(ours.links.len(), theirs.links.len(), "{what}: links");
    assert_eq!(ours.joints.len(), theirs.joints.len(), "{what}: joints");
    for (l, t) in ours.links.iter().zip(&theirs.links) {
        assert_eq!(l.name, t.name, "{what}: link order");
        // urdf-rs fills an absent <inertial> with zeros: both are then massless.
        let i = &t.inertial.inertia;
        let inertia_com = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
        let want = if t.inertial.mass.value == 0.0 {
            SpatialInertia::ZERO
        } else {
            SpatialInertia::from_com(t.inertial.mass.value, Vector3::zeros(), inertia_com)
                .to_parent(&pose_from_xyz_rpy(t.inertial.origin.xyz.0, t.inertial.origin.rpy.0))
        };
        assert!(close(l.inertia.mass, want.mass), "{what}: {} mass", l.name);
        assert!((l.inertia.first_moment - want.first_moment).amax() <= 1e-12, "{what}: {} CoM", l.name);
        assert!((l.inertia.inertia_origin - want.inertia_origin).amax() <= 1e-12, "{what}: {} inertia", l.name);
        assert_eq!(l.visuals.len(), t.visual.len(), "{what}: {} visuals", l.name);
        assert_eq!(l.collisions.len(), t.collision.len(), "{what}: {} collisions", l.name);
        for (s, v) in l.visuals.iter().zip(&t.visual) {
            assert!(same_pose(&s.origin, &v.origin), "{what}: {} visual origin", l.name);
            same_geometry(&s.geometry, &v.geometry, what, &l.name);
        }
        for (s, c) in l.collisions.iter().zip(&t.collision) {
            assert!(same_pose(&s.origin, &c.origin), "{what}: {} collision origin", l.name);
            same_geometry(&s.geometry, &c.geometry, what, &l.name);
        }
    }
    for (j, t) in ours.joints.iter().zip(&theirs.joints) {
        assert_eq!(j.name, t.name, "{what}: joint order");
        let kind = match t.joint_type {
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Floating => JointKind::Floating,
            urdf_rs::JointType::Planar => JointKind::Planar,
            urdf_rs::JointType::Spherical => unreachable!("not in these files"),
        };
        assert_eq!(j.kind, kind, "{what}: {} type", j.name);
        assert_eq!(ours.links[j.parent].name, t.parent.link, "{what}: {} parent", j.name);
        assert_eq!(ours.links[j.child].name, t.child.link, "{what}: {} child", j.name);
        assert!(same_pose(&j.origin, &t.origin), "{what}: {} origin", j.name);
        if j.kind != JointKind::Fixed {
            let axis = Vector3::from(t.axis.xyz.0).normalize();
            assert!((j.axis.into_inner() - axis).amax() <= 1e-12, "{what}: {} axis", j.name);
        }
        if let Some(l) = j.limit {
            let tl = &t.limit;
            assert!(
                close(l.lower, tl.lower)
                    && close(l.upper, tl.upper)
                    && close(l.effort, tl.effort)
                    && close(l.velocity, tl.velocity),
                "{what}: {} limit",
                j.name
            );
        }
        assert!(close(j.damping, t.dynamics.as_ref().map_or(0.0, |d| d.damping)), "{what}: {} damping", j.name);
        let mimic = t.mimic.as_ref().map(|m| (m.joint.clone(), m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0)));
        assert_eq!(j.mimic, mimic, "{what}: {} mimic", j.name);
    }
}

fn same_geometry(g: &Geometry, t: &urdf_rs::Geometry, what: &str, link: &str) {
    let ok = match (g, t) {
        (Geometry::Box { size }, urdf_rs::Geometry::Box { size: s }) => (size - Vector3::from(s.0)).amax() <= 1e-15,
        (Geometry::Cylinder { radius, length }, urdf_rs::Geometry::Cylinder { radius: r, length: l })
        | (Geometry::Cylinder { radius, length }, urdf_rs::Geometry::Capsule { radius: r, length: l }) => {
            close(*radius, *r) && close(*length, *l)
        }
        (Geometry::Sphere { radius }, urdf_rs::Geometry::Sphere { radius: r }) => close(*radius, *r),
        (Geometry::Mesh { filename, scale }, urdf_rs::Geometry::Mesh { filename: f, scale: s }) => {
            filename == f && s.as_ref().map_or([1.0; 3], |v| v.0) == [scale.x, scale.y, scale.z]
        }
        _ => false,
    };
    assert!(ok, "{what}: {link}: {g:?} vs {t:?}");
}

#[test]
fn makers_urdfs_read_alike() {
    for path in [
        "tests/fixtures/reference/baxter_description/urdf/baxter.urdf",
        "tests/fixtures/reference/panda_description/urdf/panda.urdf",
        "tests/fixtures/reference/ur_description/urdf/ur5_robot.urdf",
    ] {
        compare(&std::fs::read_to_string(common::repo(path)).unwrap(), path);
    }
}

#[test]
fn project_urdfs_read_alike() {
    let mut n = 0;
    for e in std::fs::read_dir(common::repo("urdf")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "urdf") {
            compare(&std::fs::read_to_string(&p).unwrap(), &p.display().to_string());
            n += 1;
        }
    }
    assert!(n >= 1);
}

#[test]
fn generated_trees_read_alike() {
    compare(&urdf_gen::serial_chain(200), "chain of 200");
    use urdf_gen::{GenLink, Kind, Mass};
    let kinds = [Kind::Fixed, Kind::Revolute, Kind::Prismatic, Kind::Continuous];
    let masses = [Mass::Body(1.5), Mass::ZeroInertial, Mass::None];
    let links: Vec<GenLink> = (0..40)
        .map(|i| GenLink {
            parent: (i * 7) % (i + 1),
            kind: kinds[i % 4],
            axis: [0.3, -0.2 + 0.01 * i as f64, 0.9],
            origin: [0.1, -0.05, 0.02 * i as f64, 0.3, -0.2, 0.1 * i as f64],
            mass: masses[i % 3],
        })
        .collect();
    compare(&urdf_gen::tree_urdf(&links), "generated tree");
}
