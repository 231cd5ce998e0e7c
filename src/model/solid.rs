//! The geometry of a rigid object in its own frame: a box, a cylinder (axis
//! along z), a sphere (all three centred on the frame's origin) or a closed
//! triangle mesh (in its file's frame). Where it touches a plane below it, and
//! whether its centre of mass stands over that support.

use nalgebra::{Point3, Vector3};

use crate::model::mesh::TriMesh;
use crate::spatial::Pose;

/// A rigid object's shape.
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// A box of these edge lengths (m), centred.
    Box {
        /// Edge lengths along x, y, z (m).
        size: Vector3<f64>,
    },
    /// A cylinder along z, centred.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along z (m).
        length: f64,
    },
    /// A sphere, centred.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A closed mesh in its own frame.
    Mesh(TriMesh),
}

/// Points on a cylinder's rim used to find its support (per rim).
const RIM_POINTS: usize = 256;

impl Solid {
    /// Its name in files and messages.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Solid::Box { .. } => "box",
            Solid::Cylinder { .. } => "cylinder",
            Solid::Sphere { .. } => "sphere",
            Solid::Mesh(_) => "mesh",
        }
    }

    /// The edge lengths of its bounding box in its own frame (m), and that box's centre.
    #[must_use]
    pub fn bounding_box(&self) -> (Vector3<f64>, Vector3<f64>) {
        match self {
            Solid::Box { size } => (*size, Vector3::zeros()),
            Solid::Cylinder { radius, length } => (Vector3::new(2.0 * radius, 2.0 * radius, *length), Vector3::zeros()),
            Solid::Sphere { radius } => (Vector3::repeat(2.0 * radius), Vector3::zeros()),
            Solid::Mesh(m) => {
                let (lo, hi) = m.bounds();
                (hi - lo, (hi + lo) / 2.0)
            }
        }
    }

    /// Points of its surface whose lowest ones make its support on a plane:
    /// the box's corners, both rims of the cylinder, the mesh's vertices; the
    /// sphere's lowest point at `pose`. In the frame `pose` places it in.
    fn support_candidates(&self, pose: &Pose) -> Vec<Point3<f64>> {
        match self {
            Solid::Box { size } => (0..8)
                .map(|k| {
                    let c = Vector3::new(
                        if k & 1 == 0 { -0.5 } else { 0.5 },
                        if k & 2 == 0 { -0.5 } else { 0.5 },
                        if k & 4 == 0 { -0.5 } else { 0.5 },
                    );
                    pose * Point3::from(c.component_mul(size))
                })
                .collect(),
            Solid::Cylinder { radius, length } => {
                let mut out = Vec::with_capacity(2 * RIM_POINTS + 2);
                for z in [-length / 2.0, length / 2.0] {
                    for k in 0..RIM_POINTS {
                        let a = std::f64::consts::TAU * k as f64 / RIM_POINTS as f64;
                        out.push(pose * Point3::new(radius * a.cos(), radius * a.sin(), z));
                    }
                    // The rim's exact lowest point, which the samples may miss.
                    let axis = pose.rotation * Vector3::z();
                    let down = Vector3::new(0.0, 0.0, -1.0);
                    let radial = down - axis * axis.dot(&down);
                    let centre = pose * Point3::new(0.0, 0.0, z);
                    if radial.norm() > 1e-12 {
                        out.push(centre + radial.normalize() * *radius);
                    }
                }
                out
            }
            Solid::Sphere { radius } => {
                vec![pose * Point3::origin() - Vector3::new(0.0, 0.0, *radius)]
            }
            Solid::Mesh(m) => m.vertices.iter().map(|v| pose * v).collect(),
        }
    }

    /// The height of its lowest point at `pose` (m).
    #[must_use]
    pub fn lowest_point(&self, pose: &Pose) -> f64 {
        self.support_candidates(pose).iter().map(|p| p.z).fold(f64::INFINITY, f64::min)
    }

    /// How far (m, horizontally) the point `com` (in the frame `pose` places
    /// the solid in) lies outside the solid's support on a plane at its lowest
    /// point: the convex hull of its points within `tolerance` of that plane;
    /// 0 when it is over the support.
    #[must_use]
    pub fn com_outside_support(&self, pose: &Pose, com: &Point3<f64>, tolerance: f64) -> f64 {
        let pts = self.support_candidates(pose);
        let low = pts.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        let foot: Vec<[f64; 2]> = pts.iter().filter(|p| p.z <= low + tolerance).map(|p| [p.x, p.y]).collect();
        outside_hull(&convex_hull(foot), [com.x, com.y])
    }
}

/// The convex hull of points in the plane, counter-clockwise (Andrew's monotone chain).
fn convex_hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let it: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass == 0 { Box::new(pts.iter()) } else { Box::new(pts.iter().rev()) };
        for &p in it {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Distance of `p` outside the convex polygon `hull` (counter-clockwise; a
/// point or a segment when it has fewer than three corners), 0 inside.
fn outside_hull(hull: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let seg = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
        ((p[0] - a[0] - t * dx).powi(2) + (p[1] - a[1] - t * dy).powi(2)).sqrt()
    };
    match hull.len() {
        0 => f64::INFINITY,
        1 => seg(hull[0], hull[0]),
        2 => seg(hull[0], hull[1]),
        n => {
            let inside = (0..n).all(|i| {
                let (a, b) = (hull[i], hull[(i + 1) % n]);
                (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0
            });
            if inside {
                0.0
            } else {
                (0..n).map(|i| seg(hull[i], hull[(i + 1) % n])).fold(f64::INFINITY, f64::min)
            }
        }
    }
}
