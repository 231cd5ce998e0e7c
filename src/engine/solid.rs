//! A [`Solid`]'s mass properties and its collider, through parry3d: the one
//! place where an object's shape meets the engine.

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::prelude::{ColliderBuilder, MassProperties};

use crate::engine::convert::{vec_from_glam, vec_to_glam};
use crate::model::Solid;
use crate::spatial::SpatialInertia;

/// A solid's volume (m³), centre of mass in its frame (m) and its inertia
/// about that centre at density 1 (m⁵; times the density in kg/m³ gives kg·m²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeProperties {
    /// Enclosed volume (m³).
    pub volume: f64,
    /// Centre of volume in the solid's frame (m).
    pub com: Vector3<f64>,
    /// Second moment of the volume about `com`, the solid's axes (m⁵).
    pub inertia_unit: Matrix3<f64>,
}

impl VolumeProperties {
    /// The inertia about the CoM (kg·m²) of the solid with `mass` spread uniformly.
    #[must_use]
    pub fn inertia_com(&self, mass: f64) -> Matrix3<f64> {
        self.inertia_unit * (mass / self.volume)
    }
}

/// The volume, centre and unit inertia of `solid`: closed forms for the box
/// (as [`SpatialInertia::uniform_box`]), parry3d's mass properties for the
/// cylinder, the sphere and the mesh (of the closed volume it bounds).
#[must_use]
pub fn volume_properties(solid: &Solid) -> VolumeProperties {
    let from_parry = |m: MassProperties, volume: f64| VolumeProperties {
        volume,
        com: vec_from_glam(m.local_com),
        inertia_unit: glam_matrix(&m.reconstruct_inertia_matrix()),
    };
    match solid {
        Solid::Box { size } => VolumeProperties {
            volume: size.x * size.y * size.z,
            com: Vector3::zeros(),
            inertia_unit: SpatialInertia::uniform_box(size.x * size.y * size.z, *size).inertia_com(),
        },
        Solid::Cylinder { radius, length } => {
            // parry's cylinder runs along y; the solid's along z.
            let m = MassProperties::from_cylinder(1.0, length / 2.0, *radius);
            let i = glam_matrix(&m.reconstruct_inertia_matrix());
            let swap = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0);
            VolumeProperties {
                volume: std::f64::consts::PI * radius * radius * length,
                com: Vector3::zeros(),
                inertia_unit: swap * i * swap,
            }
        }
        Solid::Sphere { radius } => {
            from_parry(MassProperties::from_ball(1.0, *radius), 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3))
        }
        Solid::Mesh(mesh) => {
            // parry's own sum over signed tetrahedra, kept as a matrix: its
            // `MassProperties::from_trimesh` diagonalises it, and for a solid
            // with two equal principal moments (a regular prism) the axes it
            // finds turn the moments (found by tests/shapes.rs).
            use parry3d_f64::mass_properties::details::{
                tetrahedron_unit_inertia_tensor_wrt_point, trimesh_signed_volume_and_center_of_mass,
            };
            let v: Vec<_> = mesh.vertices.iter().map(|p| vec_to_glam(&p.coords)).collect();
            let (volume, com) = trimesh_signed_volume_and_center_of_mass(&v, &mesh.triangles);
            let mut sum = rapier3d_f64::math::Matrix::ZERO;
            for t in &mesh.triangles {
                let [a, b, c] = t.map(|i| v[i as usize]);
                let tet = parry3d_f64::shape::Tetrahedron::new(com, a, b, c).signed_volume();
                sum += tetrahedron_unit_inertia_tensor_wrt_point(com, com, a, b, c) * tet;
            }
            VolumeProperties { volume, com: vec_from_glam(com), inertia_unit: glam_matrix(&sum) }
        }
    }
}

fn glam_matrix(m: &rapier3d_f64::math::Matrix) -> Matrix3<f64> {
    Matrix3::from_column_slice(&m.to_cols_array())
}

/// A collider builder of `solid` in its own frame: a cuboid, a cylinder turned
/// onto z, a ball, or a convex decomposition of the mesh (parry's V-HACD), so
/// a concave object is concave in the simulation too.
pub fn collider(solid: &Solid) -> ColliderBuilder {
    match solid {
        Solid::Box { size } => ColliderBuilder::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0),
        Solid::Cylinder { radius, length } => ColliderBuilder::cylinder(length / 2.0, *radius)
            .rotation(vec_to_glam(&Vector3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0))),
        Solid::Sphere { radius } => ColliderBuilder::ball(*radius),
        Solid::Mesh(mesh) => {
            let v: Vec<_> = mesh.vertices.iter().map(|p| vec_to_glam(&p.coords)).collect();
            ColliderBuilder::convex_decomposition(&v, &mesh.triangles)
        }
    }
}
