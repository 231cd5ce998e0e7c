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
/// onto z, a ball, or the mesh's own triangles, so a concave object is
/// concave in the simulation too.
pub fn collider(solid: &Solid) -> ColliderBuilder {
    match solid {
        Solid::Box { size } => ColliderBuilder::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0),
        Solid::Cylinder { radius, length } => ColliderBuilder::cylinder(length / 2.0, *radius)
            .rotation(vec_to_glam(&Vector3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0))),
        Solid::Sphere { radius } => ColliderBuilder::ball(*radius),
        Solid::Mesh(mesh) => {
            // The triangles themselves: exact where the object stands and where
            // it is touched. With parry's default convex decomposition the
            // shipped mug rocked and slid 5 mm on the table before the grasp
            // and every run ended misplaced. Contacts of a triangle mesh with
            // the convex table and pads are supported; with another mesh they are not needed.
            let v: Vec<_> = mesh.vertices.iter().map(|p| vec_to_glam(&p.coords)).collect();
            ColliderBuilder::trimesh(v.clone(), mesh.triangles.clone())
                .unwrap_or_else(|_| ColliderBuilder::convex_decomposition(&v, &mesh.triangles))
        }
    }
}

/// Where a line crosses a solid once: it enters at `enter` and leaves at
/// `leave` (distances along the line's unit direction), with the outward
/// normals there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chord {
    /// Where the line enters (m along it).
    pub enter: f64,
    /// Where it leaves (m along it).
    pub leave: f64,
    /// The outward normal where it enters.
    pub normal_enter: Vector3<f64>,
    /// The outward normal where it leaves.
    pub normal_leave: Vector3<f64>,
}

/// Ray and contact queries on a solid (parry3d), built once: its surface for
/// rays (the mesh's triangles, or the primitive), its body for penetration
/// (a mesh's convex decomposition, so a concave object's hollow stays empty).
pub struct SolidQuery {
    surface: parry3d_f64::shape::SharedShape,
    body: parry3d_f64::shape::SharedShape,
    /// The shapes' frame in the solid's (parry's cylinder runs along y).
    local: rapier3d_f64::math::Pose,
}

impl std::fmt::Debug for SolidQuery {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolidQuery").field("surface", &self.surface.shape_type()).finish_non_exhaustive()
    }
}

/// At most this many surface crossings along one line.
const MAX_CROSSINGS: usize = 64;

impl SolidQuery {
    /// The queries of `solid`.
    #[must_use]
    pub fn new(solid: &Solid) -> SolidQuery {
        SolidQuery::build(solid, true)
    }

    /// Rays only: a mesh's body is its surface (no convex decomposition made).
    #[must_use]
    pub fn rays_only(solid: &Solid) -> SolidQuery {
        SolidQuery::build(solid, false)
    }

    fn build(solid: &Solid, body: bool) -> SolidQuery {
        use parry3d_f64::shape::SharedShape;
        use rapier3d_f64::math::{Pose as GPose, Rotation};
        let (shape, local) = match solid {
            Solid::Box { size } => (SharedShape::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0), GPose::IDENTITY),
            Solid::Cylinder { radius, length } => (
                SharedShape::cylinder(length / 2.0, *radius),
                GPose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2)),
            ),
            Solid::Sphere { radius } => (SharedShape::ball(*radius), GPose::IDENTITY),
            Solid::Mesh(mesh) => {
                let v: Vec<_> = mesh.vertices.iter().map(|p| vec_to_glam(&p.coords)).collect();
                let surface = SharedShape::trimesh(v.clone(), mesh.triangles.clone())
                    .unwrap_or_else(|_| SharedShape::convex_decomposition(&v, &mesh.triangles));
                let body = if body { SharedShape::convex_decomposition(&v, &mesh.triangles) } else { surface.clone() };
                return SolidQuery { surface, body, local: GPose::IDENTITY };
            }
        };
        SolidQuery { surface: shape.clone(), body: shape, local }
    }

    /// Every chord of the line `origin + s dir` (solid frame, `dir` a unit
    /// vector) through the solid, for |s| up to `reach`, in order along it.
    #[must_use]
    pub fn chords(&self, origin: &Vector3<f64>, dir: &Vector3<f64>, reach: f64) -> Vec<Chord> {
        use parry3d_f64::query::Ray;
        let d = vec_to_glam(dir);
        let mut s = -reach;
        let mut hits: Vec<(f64, Vector3<f64>)> = Vec::new();
        while hits.len() < MAX_CROSSINGS {
            let ray = Ray::new(vec_to_glam(&(origin + dir * s)), d);
            let Some(hit) = self.surface.cast_ray_and_get_normal(&self.local, &ray, 2.0 * reach, false) else {
                break;
            };
            s += hit.time_of_impact;
            if s > reach {
                break;
            }
            hits.push((s, vec_from_glam(hit.normal)));
            s += 1e-9;
        }
        // Crossings alternate in and out of a closed surface; each normal is
        // made outward by its role (against the line going in, along it going out).
        hits.chunks_exact(2)
            .map(|p| {
                let (enter, n0) = p[0];
                let (leave, n1) = p[1];
                let n0 = if n0.dot(dir) > 0.0 { -n0 } else { n0 };
                let n1 = if n1.dot(dir) < 0.0 { -n1 } else { n1 };
                Chord { enter, leave, normal_enter: n0, normal_leave: n1 }
            })
            .collect()
    }

    /// What two pads closing along the unit `dir` through `point` (solid
    /// frame) hold: the chord that holds the point when it is inside the
    /// solid (a part of it); when it is in a hollow (a mug's inside), the whole
    /// object across, from the line's first entry to its last exit, if the
    /// solid lies on both sides; else nothing.
    #[must_use]
    pub fn width_through(&self, point: &Vector3<f64>, dir: &Vector3<f64>, reach: f64) -> Option<Chord> {
        let chords = self.chords(point, dir, reach);
        if let Some(c) = chords.iter().find(|c| c.enter <= 1e-12 && c.leave >= -1e-12) {
            return Some(*c);
        }
        match (chords.first(), chords.last()) {
            (Some(a), Some(b)) if a.leave < 0.0 && b.enter > 0.0 => Some(Chord {
                enter: a.enter,
                leave: b.leave,
                normal_enter: a.normal_enter,
                normal_leave: b.normal_leave,
            }),
            _ => None,
        }
    }

    /// How deep (m, > 0) a box of `half_extents` at `pose` (solid frame)
    /// reaches into the solid's body, if it does.
    #[must_use]
    pub fn penetration(&self, half_extents: &Vector3<f64>, pose: &crate::spatial::Pose) -> Option<f64> {
        let part = parry3d_f64::shape::Cuboid::new(vec_to_glam(half_extents));
        let c = parry3d_f64::query::contact(
            &crate::engine::convert::pose_to_glam(pose),
            &part,
            &self.local,
            self.body.as_ref(),
            0.0,
        );
        match c {
            Ok(Some(c)) if c.dist < 0.0 => Some(-c.dist),
            _ => None,
        }
    }
}

/// Pairs of triangles whose boxes overlap that [`crossing_triangles`] tests at most.
pub const CROSSING_BUDGET: usize = 2_000_000;

/// The first two triangles of `mesh` (0-based, in order) that touch or cross
/// without sharing a corner, if any: a surface that runs through itself.
/// Pairs come from a sweep over the triangles' boxes along x; `Err(n)` when
/// more than `budget` pairs would need the exact test (`n` tested, none found).
pub fn crossing_triangles(mesh: &crate::model::TriMesh, budget: usize) -> Result<Option<(usize, usize)>, usize> {
    use parry3d_f64::shape::Triangle;
    let corners = |t: &[u32; 3]| t.map(|i| mesh.vertices[i as usize].coords);
    let boxes: Vec<(Vector3<f64>, Vector3<f64>)> = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = corners(t);
            (a.inf(&b).inf(&c), a.sup(&b).sup(&c))
        })
        .collect();
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&i, &j| boxes[i].0.x.total_cmp(&boxes[j].0.x).then(i.cmp(&j)));
    let mut tested = 0usize;
    let mut found: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].0.x > boxes[i].1.x {
                break;
            }
            let overlap = (1..3).all(|d| boxes[j].0[d] <= boxes[i].1[d] && boxes[i].0[d] <= boxes[j].1[d]);
            let (ti, tj) = (&mesh.triangles[i], &mesh.triangles[j]);
            if !overlap || ti.iter().any(|v| tj.contains(v)) {
                continue;
            }
            tested += 1;
            if tested > budget {
                return Err(tested - 1);
            }
            let ([a, b, c], [d, e, f]) = (corners(ti), corners(tj));
            let (p, q) = (
                Triangle::new(vec_to_glam(&a), vec_to_glam(&b), vec_to_glam(&c)),
                Triangle::new(vec_to_glam(&d), vec_to_glam(&e), vec_to_glam(&f)),
            );
            let id = rapier3d_f64::math::Pose::IDENTITY;
            if parry3d_f64::query::intersection_test(&id, &p, &id, &q).is_ok_and(|x| x.intersecting) {
                let pair = (i.min(j), i.max(j));
                found = Some(found.map_or(pair, |f| f.min(pair)));
            }
        }
    }
    Ok(found)
}
