//! Triangle meshes from OBJ (tobj), STL (stl_io) and COLLADA (mesh-loader)
//! files, and the check that
//! one bounds a solid: finite vertices, no degenerate triangle, every edge
//! shared by exactly two triangles that run it in opposite directions (closed
//! and consistently oriented), and a positive enclosed volume (normals out).
//!
//! Vertices with exactly the same coordinates are merged (an STL file is a
//! triangle soup; an OBJ file may repeat positions), so that edges can be
//! matched. Coordinates are in the file's own frame, multiplied by `scale`.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Point3, Vector3};

use crate::error::Error;

/// The largest mesh read without `--allow-large`, in triangles.
pub const MAX_TRIANGLES: usize = 200_000;

/// A closed triangle mesh (vertices in metres, triangles counter-clockwise seen from outside).
#[derive(Clone, Debug, PartialEq)]
pub struct TriMesh {
    /// The vertices, each once.
    pub vertices: Vec<Point3<f64>>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

fn bad(path: &Path, reason: String) -> Error {
    Error::InvalidField { path: path.display().to_string(), field: "mesh".into(), reason }
}

impl TriMesh {
    /// Read `path` (`.obj`, `.stl` or `.dae`), its coordinates times `scale`, and
    /// check that it bounds a solid. `max_triangles` bounds its size.
    pub fn from_file(path: &Path, scale: f64, max_triangles: usize) -> Result<TriMesh, Error> {
        let (positions, triangles) = read_soup(path, max_triangles)?;
        if !(scale.is_finite() && scale > 0.0) {
            return Err(Error::InvalidField {
                path: path.display().to_string(),
                field: "scale".into(),
                reason: format!("must be a positive number, got {scale:?}"),
            });
        }
        TriMesh::from_parts(path, &positions, &triangles, scale)
    }

    /// Read `path` (`.obj`, `.stl` or `.dae`) as a surface to draw, its coordinates
    /// times `scale` per axis: equal positions merged, degenerate triangles
    /// dropped, no check that it bounds a solid (a robot's visual meshes
    /// often do not).
    pub fn surface_from_file(path: &Path, scale: Vector3<f64>, max_triangles: usize) -> Result<TriMesh, Error> {
        let (positions, triangles) = read_soup(path, max_triangles)?;
        let mut mesh = indexed(path, &positions, &triangles, |p| scale.component_mul(&Vector3::from(*p)).into())?;
        mesh.triangles.retain(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
        if mesh.triangles.is_empty() {
            return Err(bad(path, "no triangles".into()));
        }
        Ok(mesh)
    }

    /// A mesh from positions and triangles (indices into them), checked as
    /// [`TriMesh::from_file`] does; `path` names it in errors.
    pub fn from_parts(
        path: &Path,
        positions: &[[f64; 3]],
        triangles: &[[usize; 3]],
        scale: f64,
    ) -> Result<TriMesh, Error> {
        if triangles.is_empty() {
            return Err(bad(path, "no triangles".into()));
        }
        let mesh = indexed(path, positions, triangles, |p| p.map(|x| x * scale))?;
        for (k, t) in mesh.triangles.iter().enumerate() {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            let area2 = (b - a).cross(&(c - a)).norm();
            let longest = [(b - a).norm(), (c - b).norm(), (a - c).norm()].into_iter().fold(0.0, f64::max);
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || area2 <= 1e-12 * longest * longest {
                return Err(bad(path, format!("triangle {} is degenerate (its corners {a}, {b}, {c})", k + 1)));
            }
        }
        mesh.check_closed(path)?;
        let v = mesh.volume();
        let extent = mesh.extent();
        if v <= 1e-9 * extent * extent * extent {
            return Err(bad(
                path,
                if v < 0.0 {
                    format!("its triangles face inward (the enclosed volume is {v:e} m³): reverse their order")
                } else {
                    format!("it encloses no volume ({v:e} m³)")
                },
            ));
        }
        Ok(mesh)
    }

    /// Every edge shared by exactly two triangles that run it in opposite
    /// directions; else an error naming an edge and what is wrong with it.
    fn check_closed(&self, path: &Path) -> Result<(), Error> {
        // Directed edge -> how many triangles run it that way.
        let mut directed: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * self.triangles.len());
        for t in &self.triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *directed.entry((a, b)).or_insert(0) += 1;
            }
        }
        let edge = |a: u32, b: u32| format!("{} -> {}", self.vertices[a as usize], self.vertices[b as usize]);
        let mut edges: Vec<(&(u32, u32), &u32)> = directed.iter().collect();
        edges.sort_unstable();
        for (&(a, b), &n) in edges {
            let back = directed.get(&(b, a)).copied().unwrap_or(0);
            if n > 1 {
                return Err(bad(
                    path,
                    format!("the edge {} is run the same way by {n} triangles: inconsistent orientation or a non-manifold edge", edge(a, b)),
                ));
            }
            if back == 0 {
                return Err(bad(
                    path,
                    format!("the edge {} belongs to one triangle only: the mesh has a hole there", edge(a, b)),
                ));
            }
        }
        Ok(())
    }

    /// The enclosed volume (m³; negative when the triangles face inward), by the divergence theorem.
    #[must_use]
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    /// The largest extent of its bounding box (m).
    #[must_use]
    pub fn extent(&self) -> f64 {
        let (lo, hi) = self.bounds();
        (hi - lo).max()
    }

    /// The corners of its axis-aligned bounding box.
    #[must_use]
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for v in &self.vertices {
            lo = lo.inf(&v.coords);
            hi = hi.sup(&v.coords);
        }
        (lo, hi)
    }

    /// This surface with at most `max_triangles` triangles, for drawing: its
    /// vertices merged into the cells of a grid (each cell's vertices become
    /// their mean), triangles that collapse or repeat dropped. The cell is the
    /// smallest found by bisection (40 halvings at most) that meets the bound;
    /// `self` unchanged when it already does.
    #[must_use]
    pub fn simplified(&self, max_triangles: usize) -> TriMesh {
        if self.triangles.len() <= max_triangles {
            return self.clone();
        }
        let (lo, hi) = self.bounds();
        let size = (hi - lo).norm().max(f64::MIN_POSITIVE);
        let (mut fine, mut coarse) = (0.0, size);
        let mut best = self.clustered(coarse, &lo);
        for _ in 0..40 {
            let cell = 0.5 * (fine + coarse);
            let m = self.clustered(cell, &lo);
            if m.triangles.len() <= max_triangles {
                coarse = cell;
                best = m;
            } else {
                fine = cell;
            }
            if coarse - fine < 1e-3 * coarse {
                break;
            }
        }
        best
    }

    /// The vertices merged into the cells of a grid of edge `cell` from `origin`.
    fn clustered(&self, cell: f64, origin: &Vector3<f64>) -> TriMesh {
        let mut index: HashMap<[i64; 3], u32> = HashMap::new();
        let mut sums: Vec<(Vector3<f64>, f64)> = Vec::new();
        let map: Vec<u32> = self
            .vertices
            .iter()
            .map(|v| {
                let key = ((v.coords - origin) / cell).map(|x| x.floor() as i64);
                let k = *index.entry([key.x, key.y, key.z]).or_insert_with(|| {
                    sums.push((Vector3::zeros(), 0.0));
                    (sums.len() - 1) as u32
                });
                sums[k as usize].0 += v.coords;
                sums[k as usize].1 += 1.0;
                k
            })
            .collect();
        let vertices = sums.iter().map(|(s, n)| Point3::from(s / *n)).collect();
        let mut seen = std::collections::HashSet::new();
        let mut triangles = Vec::new();
        for t in &self.triangles {
            let t = t.map(|i| map[i as usize]);
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                continue;
            }
            // The same three corners in any order (rotations kept distinct from reversals).
            let r = (0..3).map(|k| [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]).min().unwrap_or(t);
            if seen.insert(r) {
                triangles.push(t);
            }
        }
        TriMesh { vertices, triangles }
    }
}

/// Positions, and triangles as indices into them.
type Soup = (Vec<[f64; 3]>, Vec<[usize; 3]>);

/// The positions and triangles of `path` (`.obj`, `.stl` or `.dae`), as in the file;
/// at most `max_triangles`.
fn read_soup(path: &Path, max_triangles: usize) -> Result<Soup, Error> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let bytes = std::fs::read(path).map_err(|error| Error::Io { path: path.to_path_buf(), error })?;
    let (positions, triangles): (Vec<[f64; 3]>, Vec<[usize; 3]>) = match ext.as_deref() {
        Some("obj") => {
            let opts = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
            let (models, _) =
                tobj::load_obj_buf(&mut std::io::Cursor::new(&bytes), &opts, |_| Err(tobj::LoadError::OpenFileFailed))
                    .map_err(|e| bad(path, format!("not a readable OBJ file: {e}")))?;
            let mut positions = Vec::new();
            let mut triangles = Vec::new();
            for m in &models {
                let base = positions.len();
                positions.extend(m.mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
                triangles.extend(
                    m.mesh
                        .indices
                        .chunks_exact(3)
                        .map(|t| [base + t[0] as usize, base + t[1] as usize, base + t[2] as usize]),
                );
            }
            (positions, triangles)
        }
        Some("stl") => {
            let mesh = stl_io::read_stl(&mut std::io::Cursor::new(&bytes))
                .map_err(|e| bad(path, format!("not a readable STL file: {e}")))?;
            let positions = mesh.vertices.iter().map(|v| v.0.map(f64::from)).collect();
            (positions, mesh.faces.iter().map(|f| f.vertices).collect())
        }
        Some("dae") => {
            // COLLADA by mesh-loader: its unit, up axis and node transforms applied.
            let scene = mesh_loader::collada::from_slice(&bytes)
                .map_err(|e| bad(path, format!("not a readable COLLADA (.dae) file: {e}")))?;
            let mut positions = Vec::new();
            let mut triangles = Vec::new();
            for m in &scene.meshes {
                let base = positions.len();
                positions.extend(m.vertices.iter().map(|v| v.map(f64::from)));
                triangles.extend(m.faces.iter().map(|f| f.map(|i| base + i as usize)));
            }
            (positions, triangles)
        }
        _ => return Err(bad(path, "a mesh file is .obj, .stl or .dae".into())),
    };
    if triangles.len() > max_triangles {
        return Err(bad(
            path,
            format!("{} triangles, more than {max_triangles} (--allow-large lifts the bound)", triangles.len()),
        ));
    }
    Ok((positions, triangles))
}

/// The positions after `f`, those equal bit for bit merged (`+ 0.0` makes −0
/// and +0 one), and the triangles as indices into them, unchecked; an error names a
/// non-finite position or a triangle naming a position that is not there.
fn indexed(
    path: &Path,
    positions: &[[f64; 3]],
    triangles: &[[usize; 3]],
    f: impl Fn(&[f64; 3]) -> [f64; 3],
) -> Result<TriMesh, Error> {
    if let Some((i, p)) = positions.iter().enumerate().find(|(_, p)| p.iter().any(|x| !x.is_finite())) {
        return Err(bad(path, format!("vertex {} is not finite: {p:?}", i + 1)));
    }
    let mut index: HashMap<[u64; 3], u32> = HashMap::new();
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    let mut map = vec![0u32; positions.len()];
    for (i, p) in positions.iter().enumerate() {
        let q = f(p).map(|x| x + 0.0);
        let key = q.map(f64::to_bits);
        map[i] = *index.entry(key).or_insert_with(|| {
            vertices.push(Point3::from(q));
            (vertices.len() - 1) as u32
        });
    }
    let mut tris = Vec::with_capacity(triangles.len());
    for (k, t) in triangles.iter().enumerate() {
        if let Some(&i) = t.iter().find(|&&i| i >= positions.len()) {
            return Err(bad(path, format!("triangle {} names vertex {}, of {}", k + 1, i + 1, positions.len())));
        }
        tris.push(t.map(|i| map[i]));
    }
    Ok(TriMesh { vertices, triangles: tris })
}
