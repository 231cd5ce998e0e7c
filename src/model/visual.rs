//! What a recording draws of the robot: each link's URDF visuals, with mesh
//! files (OBJ, STL, COLLADA) found and read, and a primitive stand-in for a
//! link whose meshes cannot be found or read, so that every link of the arm is
//! drawn. A robot's meshes beyond [`DRAWN_TRIANGLES`] in all are simplified
//! for drawing.
//!
//! **Where a mesh is looked for.** `package://PKG/REST` in each search folder
//! `DIR`, in order: `DIR/PKG/REST`, then `DIR/S` for every tail `S` of `REST`
//! of at least two path components, longest first (so a package copied
//! without its outer folders is still found). `file:///abs` is `/abs`; any
//! other name is relative to the URDF's folder. The search folders are the
//! ones given (`--mesh-path`, then the scene's `[robot] mesh_path`), then the
//! URDF's folder and the two above it (a package's `urdf/` beside its
//! `meshes/`).
//!
//! **Stand-ins.** A link whose visuals are all missing meshes, or an arm link
//! with no visual at all, is drawn as a cylinder from its frame's origin to
//! each child joint's origin (radius a tenth of the length, 10 to 40 mm), or a
//! 30 mm sphere when it has no child joint away from its origin.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Rotation3, Unit, Vector3};

use crate::model::urdf::Geometry;
use crate::model::{RobotTree, Solid, TriMesh};
use crate::spatial::Pose;

/// The grey of a visual without a colour.
const GREY: [f64; 4] = [0.69, 0.69, 0.72, 1.0];
/// The colour of a stand-in.
const STAND_IN: [f64; 4] = [0.95, 0.6, 0.2, 0.8];

/// One shape to draw in a link's frame.
#[derive(Clone, Debug)]
pub struct Part {
    /// Its shape.
    pub solid: Arc<Solid>,
    /// `link_from_part`.
    pub pose: Pose,
    /// RGBA in 0..1.
    pub rgba: [f64; 4],
}

/// What is drawn of one link.
#[derive(Clone, Debug)]
pub struct LinkDrawing {
    /// The URDF link's name (its `/tf` frame).
    pub link: String,
    /// The shapes, in the URDF's order of visuals.
    pub parts: Vec<Part>,
    /// The parts are a stand-in, not the URDF's visuals.
    pub stand_in: bool,
}

/// A mesh that could not be drawn.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MissingMesh {
    /// The link whose visual names it.
    pub link: String,
    /// The file name as the URDF writes it.
    pub filename: String,
    /// Why: not found (where it was looked for), or not readable.
    pub reason: String,
}

/// The robot as a recording draws it.
#[derive(Clone, Debug, Default)]
pub struct RobotVisuals {
    /// The links drawn, in the URDF's order.
    pub links: Vec<LinkDrawing>,
    /// The meshes that could not be drawn, in the URDF's order.
    pub missing: Vec<MissingMesh>,
}

/// The file `filename` (a URDF `<mesh filename>`) names, looked for as the
/// module says: `urdf_dir` is the URDF's folder (`None` for an embedded URDF).
#[must_use]
pub fn resolve_mesh(filename: &str, urdf_dir: Option<&Path>, search: &[PathBuf]) -> Option<PathBuf> {
    let exists = |p: PathBuf| p.is_file().then_some(p);
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, rest) = rest.split_once('/')?;
        let parts: Vec<&str> = rest.split('/').filter(|s| !s.is_empty() && *s != ".").collect();
        if parts.contains(&"..") {
            return None;
        }
        for dir in search_dirs(urdf_dir, search) {
            if let Some(p) = exists(dir.join(package).join(parts.join("/"))) {
                return Some(p);
            }
            for k in 0..parts.len().saturating_sub(1) {
                if let Some(p) = exists(dir.join(parts[k..].join("/"))) {
                    return Some(p);
                }
            }
        }
        return None;
    }
    if let Some(abs) = filename.strip_prefix("file://") {
        return exists(PathBuf::from(abs));
    }
    let p = Path::new(filename);
    if p.is_absolute() {
        return exists(p.to_path_buf());
    }
    urdf_dir.and_then(|d| exists(d.join(p)))
}

/// The folders searched, in order: those given, then the URDF's folder and the two above it.
fn search_dirs(urdf_dir: Option<&Path>, search: &[PathBuf]) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = search.to_vec();
    let mut d = urdf_dir;
    for _ in 0..3 {
        let Some(dir) = d else { break };
        dirs.push(dir.to_path_buf());
        d = dir.parent().filter(|p| !p.as_os_str().is_empty());
    }
    dirs
}

/// At most this many triangles of meshes are drawn for a robot: the meshes of
/// a robot with more are each simplified ([`TriMesh::simplified`]) to their
/// share. The makers' Panda's DAE visuals have 134 913 triangles (3.6 MB on
/// `/robot_geometry` each second); the xArm7's STL meshes 41 096, drawn as
/// they are.
pub const DRAWN_TRIANGLES: usize = 50_000;

impl RobotVisuals {
    /// Every link of `tree` with visuals, meshes read (at most `max_triangles`
    /// each), and a stand-in for each link whose visuals are all missing meshes
    /// and for each of `arm_links` (indices into `tree.links`) without visuals.
    #[must_use]
    pub fn load(
        tree: &RobotTree,
        urdf_dir: Option<&Path>,
        search: &[PathBuf],
        arm_links: &[usize],
        max_triangles: usize,
    ) -> RobotVisuals {
        let mut meshes: BTreeMap<PathBuf, Result<Arc<Solid>, String>> = BTreeMap::new();
        let mut out = RobotVisuals::default();
        for (i, link) in tree.links.iter().enumerate() {
            let mut parts = Vec::new();
            for v in &link.visuals {
                let rgba = v.rgba.unwrap_or(GREY);
                let solid = match &v.geometry {
                    Geometry::Box { size } => Arc::new(Solid::Box { size: *size }),
                    Geometry::Cylinder { radius, length } => {
                        Arc::new(Solid::Cylinder { radius: *radius, length: *length })
                    }
                    Geometry::Sphere { radius } => Arc::new(Solid::Sphere { radius: *radius }),
                    Geometry::Mesh { filename, scale } => {
                        let Some(path) = resolve_mesh(filename, urdf_dir, search) else {
                            out.missing.push(MissingMesh {
                                link: link.name.clone(),
                                filename: filename.clone(),
                                reason: "not found".into(),
                            });
                            continue;
                        };
                        let read = meshes.entry(path.clone()).or_insert_with(|| {
                            TriMesh::surface_from_file(&path, *scale, max_triangles)
                                .map(|m| Arc::new(Solid::Mesh(m)))
                                .map_err(|e| e.to_string())
                        });
                        match read {
                            Ok(s) => s.clone(),
                            Err(reason) => {
                                out.missing.push(MissingMesh {
                                    link: link.name.clone(),
                                    filename: filename.clone(),
                                    reason: reason.clone(),
                                });
                                continue;
                            }
                        }
                    }
                };
                parts.push(Part { solid, pose: v.origin, rgba });
            }
            let needs_stand_in = parts.is_empty() && (!link.visuals.is_empty() || arm_links.contains(&i));
            if needs_stand_in {
                out.links.push(LinkDrawing { link: link.name.clone(), parts: stand_in(tree, i), stand_in: true });
            } else if !parts.is_empty() {
                out.links.push(LinkDrawing { link: link.name.clone(), parts, stand_in: false });
            }
        }
        out.simplify(DRAWN_TRIANGLES);
        out
    }

    /// Each mesh simplified to its share of `budget` triangles when all of
    /// them together have more.
    fn simplify(&mut self, budget: usize) {
        let mesh = |p: &Part| match p.solid.as_ref() {
            Solid::Mesh(m) => m.triangles.len(),
            _ => 0,
        };
        let total: usize = self.links.iter().flat_map(|l| &l.parts).map(mesh).sum();
        if total <= budget {
            return;
        }
        let mut done: BTreeMap<*const Solid, Arc<Solid>> = BTreeMap::new();
        for part in self.links.iter_mut().flat_map(|l| l.parts.iter_mut()) {
            if let Solid::Mesh(m) = part.solid.as_ref() {
                let share = (m.triangles.len() as f64 * budget as f64 / total as f64).floor() as usize;
                let key = Arc::as_ptr(&part.solid);
                part.solid =
                    done.entry(key).or_insert_with(|| Arc::new(Solid::Mesh(m.simplified(share.max(12))))).clone();
            }
        }
    }

    /// One line naming the meshes that could not be drawn, `None` when all were.
    #[must_use]
    pub fn warning(&self) -> Option<String> {
        let first = self.missing.first()?;
        let mut names: Vec<&str> = self.missing.iter().map(|m| m.filename.as_str()).collect();
        names.dedup();
        let shown = names.iter().take(5).copied().collect::<Vec<_>>().join(", ");
        let more = if names.len() > 5 { format!(" and {} more", names.len() - 5) } else { String::new() };
        let stand_ins = self.links.iter().filter(|l| l.stand_in).count();
        Some(format!(
            "{} mesh file(s) not drawn ({}: {}): {shown}{more}; {stand_ins} link(s) drawn as stand-ins (--mesh-path or [robot] mesh_path says where to look)",
            names.len(),
            first.filename,
            first.reason,
        ))
    }
}

/// A link's stand-in: a cylinder to each child joint's origin, or a sphere.
fn stand_in(tree: &RobotTree, link: usize) -> Vec<Part> {
    let mut parts = Vec::new();
    for &j in tree.child_joints(link) {
        let to: Vector3<f64> = tree.joints[j].origin.translation.vector;
        let length = to.norm();
        if length < 1e-3 {
            continue;
        }
        let radius = (0.1 * length).clamp(0.01, 0.04);
        let axis = Unit::new_normalize(to);
        let rotation = Rotation3::rotation_between(&Vector3::z(), &axis)
            .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
        parts.push(Part {
            solid: Arc::new(Solid::Cylinder { radius, length }),
            pose: Pose::from_parts((to / 2.0).into(), rotation),
            rgba: STAND_IN,
        });
    }
    if parts.is_empty() {
        parts.push(Part { solid: Arc::new(Solid::Sphere { radius: 0.03 }), pose: Pose::identity(), rgba: STAND_IN });
    }
    parts
}
