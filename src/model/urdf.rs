//! URDF text -> validated [`RobotTree`].
//!
//! The XML is read with roxmltree, one pass over the elements, linear in the
//! file's size (a 50,000-link chain loads in a fraction of a second; urdf-rs,
//! which postgrasp used before, takes 2.6 s on it through serde-xml-rs and a
//! re-serialisation; it remains the test oracle: `tests/urdf_oracle.rs` checks
//! that both read the makers' URDFs alike). Every complaint names the file and
//! line: exactly one root, every parent and child link exists, no link has two
//! parents, no cycles, masses non-negative and finite (0 with zero inertia: a
//! massless frame), inertias physically consistent (an inconsistent one is
//! kept with its fault: a chain refuses it on the arm, warns of it elsewhere), axes non-zero, limits
//! ordered, numbers where numbers belong, no NaN or infinity anywhere.
//!
//! Read as the URDF specification (urdfdom) says: `<origin>` defaults to the
//! identity, `<axis>` to (1, 0, 0); `<limit>` needs `velocity` (the others
//! default to 0) and is required for revolute and prismatic joints; `<mass
//! value>` and the six `<inertia>` moments are required in an `<inertial>`.
//!
//! Limitations: `<transmission>`, `<gazebo>`, `<ros2_control>` and any other
//! element outside URDF's `<link>`, `<joint>` and `<material>` are ignored, as
//! are `<calibration>` and `<safety_controller>`; mesh files are never opened
//! (their names are kept for viewers); floating and planar joints are accepted
//! in the tree but can only be locked (at their origin) when a chain is built.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Matrix3, SymmetricEigen, Unit, Vector3};

use crate::error::{Error, Result};
use crate::spatial::{pose_from_xyz_rpy, Pose, SpatialInertia};

/// Kind of a URDF joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rigid.
    Fixed,
    /// Rotation about the axis within limits.
    Revolute,
    /// Rotation about the axis without limits.
    Continuous,
    /// Translation along the axis.
    Prismatic,
    /// Six degrees of freedom (only locked in a chain).
    Floating,
    /// Motion in a plane (only locked in a chain).
    Planar,
}

/// Position, velocity and effort limits of a joint (SI units: rad or m, rad/s
/// or m/s, N·m or N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimit {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Largest torque or force.
    pub effort: f64,
    /// Largest speed.
    pub velocity: f64,
}

impl JointLimit {
    /// Distance of `x` to the nearer position limit (negative outside the range).
    #[must_use]
    pub fn position_margin(&self, x: f64) -> f64 {
        (x - self.lower).min(self.upper - x)
    }
}

/// A URDF joint after validation.
#[derive(Clone, Debug)]
pub struct Joint {
    /// Its name.
    pub name: String,
    /// Its type.
    pub kind: JointKind,
    /// Index of the parent link in [`RobotTree::links`].
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// `parent_from_joint` at zero joint position.
    pub origin: Pose,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// `None` for fixed, continuous, floating and planar joints without `<limit>`.
    pub limit: Option<JointLimit>,
    /// Viscous damping coefficient from `<dynamics damping>` (N·m·s/rad), 0 if absent.
    pub damping: f64,
    /// `(master joint, multiplier, offset)` from `<mimic>`.
    pub mimic: Option<(String, f64, f64)>,
    /// 1-based line of the `<joint>` element in the source (0 if unknown).
    pub line: u32,
}

/// Primitive or mesh geometry of a visual or collision element.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A box centred at the shape's origin.
    Box {
        /// Edge lengths (m).
        size: Vector3<f64>,
    },
    /// Axis along the shape frame's z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along z (m).
        length: f64,
    },
    /// A sphere centred at the shape's origin.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A mesh file (read only for drawing: [`crate::model::RobotVisuals`]).
    Mesh {
        /// As written (`package://`, relative or absolute).
        filename: String,
        /// The `scale` attribute per axis (1 1 1 when absent).
        scale: Vector3<f64>,
    },
}

/// A visual or collision shape attached to a link.
#[derive(Clone, Debug)]
pub struct Shape {
    /// `link_from_shape`.
    pub origin: Pose,
    /// Its geometry.
    pub geometry: Geometry,
    /// RGBA colour (visuals; resolved from named materials).
    pub rgba: Option<[f64; 4]>,
}

/// A URDF link after validation.
#[derive(Clone, Debug)]
pub struct Link {
    /// Its name.
    pub name: String,
    /// Inertia in the link frame; [`SpatialInertia::ZERO`] for a link without `<inertial>`.
    pub inertia: SpatialInertia,
    /// Why the `<inertial>` is not physically consistent (not positive
    /// definite, the triangle inequality broken, mass 0 with a rotational
    /// inertia), `None` when it is. The tree keeps such a link: a chain refuses
    /// it on a moving body and warns of it elsewhere ([`crate::model::Chain::warnings`]).
    pub inertia_fault: Option<String>,
    /// Visual shapes.
    pub visuals: Vec<Shape>,
    /// Collision shapes.
    pub collisions: Vec<Shape>,
    /// 1-based line of the `<link>` element (0 if unknown).
    pub line: u32,
}

/// One step of [`RobotTree::walk_from`]: `to` is placed from `from` through
/// `joint`; `up`: `from` is the joint's child, so `from_T_to` is the inverse of
/// the joint's `parent_from_child`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TreeStep {
    /// The joint.
    pub joint: usize,
    /// The link already placed.
    pub from: usize,
    /// The link placed by this step.
    pub to: usize,
    /// Walked from child to parent.
    pub up: bool,
}

/// A validated kinematic tree: one root, every link reachable from it through
/// exactly one chain of joints.
#[derive(Clone, Debug)]
pub struct RobotTree {
    /// The `<robot>`'s name.
    pub name: String,
    /// Where it was loaded from, for messages (a path or `<string>`).
    pub source: String,
    /// The URDF text it was parsed from.
    pub urdf_text: String,
    /// Every link.
    pub links: Vec<Link>,
    /// Every joint.
    pub joints: Vec<Joint>,
    /// Index of the root link.
    pub root: usize,
    parent_joint: Vec<Option<usize>>,
    child_joints: Vec<Vec<usize>>,
    link_index: HashMap<String, usize>,
    joint_index: HashMap<String, usize>,
}

/// Relative tolerance of the inertia checks (eigenvalue sign, triangle inequality).
const INERTIA_TOL: f64 = 1e-12;

impl RobotTree {
    /// Read and validate a URDF file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::input::read_text_bounded(path, crate::input::MAX_TEXT_FILE_BYTES, false)
            .map_err(|error| Error::Io { path: path.to_path_buf(), error })?;
        Self::from_urdf_str(&text, &path.display().to_string())
    }

    /// Parse and validate URDF text; `source` names it in messages.
    pub fn from_urdf_str(text: &str, source: &str) -> Result<Self> {
        check_nesting(text, source)?;
        let doc = roxmltree::Document::parse(text).map_err(|e| {
            let pos = e.pos();
            let at_end = matches!(e, roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode);
            let (line, column) = if at_end {
                // roxmltree reports the end of a truncated file at 1:1: name where the text ends.
                let last = text.rfind('\n').map_or(0, |i| i + 1);
                let line = u32::try_from(text.bytes().filter(|&b| b == b'\n').count() + 1).unwrap_or(u32::MAX);
                (line, u32::try_from(text[last..].chars().count() + 1).unwrap_or(u32::MAX))
            } else {
                (pos.row, pos.col)
            };
            let message =
                if at_end { format!("unexpected end of file (is it truncated?): {e}") } else { e.to_string() };
            Error::Xml { path: source.to_string(), line, column, message }
        })?;
        let root = doc.root_element();
        if root.tag_name().name() != "robot" {
            return Err(Error::Urdf {
                path: source.to_string(),
                message: format!("root element is <{}>, expected <robot>", root.tag_name().name()),
            });
        }
        let reader = Reader { source, lines: LineIndex::new(text) };
        let elements: Vec<roxmltree::Node> = root.children().filter(roxmltree::Node::is_element).collect();
        let materials = reader.materials(&elements)?;
        let (links, link_index) = reader.links(&elements, &materials)?;
        let (joints, joint_index, topology) = reader.joints(&elements, &link_index, links.len())?;
        let root_link = find_root(&links, &joints, &topology, source)?;
        Ok(RobotTree {
            name: root.attribute("name").unwrap_or("").to_string(),
            source: source.to_string(),
            urdf_text: text.to_string(),
            links,
            joints,
            root: root_link,
            parent_joint: topology.parent_joint,
            child_joints: topology.child_joints,
            link_index,
            joint_index,
        })
    }

    #[must_use]
    /// Index of a link by name.
    pub fn link_id(&self, name: &str) -> Option<usize> {
        self.link_index.get(name).copied()
    }

    #[must_use]
    /// Index of a joint by name.
    pub fn joint_id(&self, name: &str) -> Option<usize> {
        self.joint_index.get(name).copied()
    }

    /// The joint whose child is `link` (`None` for the root).
    #[must_use]
    pub fn parent_joint(&self, link: usize) -> Option<usize> {
        self.parent_joint[link]
    }

    /// Joints whose parent is `link`.
    #[must_use]
    pub fn child_joints(&self, link: usize) -> &[usize] {
        &self.child_joints[link]
    }

    /// Every link reached from `start` through the joints, breadth first, each
    /// once: the tree re-rooted at `start` (for a base link that is not the
    /// URDF's root, its ancestors are reached by walking up, the joint's
    /// transform inverted). Parents come before children in the result.
    #[must_use]
    pub fn walk_from(&self, start: usize) -> Vec<TreeStep> {
        let mut seen = vec![false; self.links.len()];
        seen[start] = true;
        let mut order = vec![start];
        let mut steps = Vec::with_capacity(self.links.len().saturating_sub(1));
        let mut i = 0;
        while i < order.len() {
            let l = order[i];
            let down = self.child_joints[l].iter().map(|&j| (j, self.joints[j].child, false));
            let up = self.parent_joint[l].map(|j| (j, self.joints[j].parent, true));
            for (joint, to, up) in down.chain(up) {
                if !seen[to] {
                    seen[to] = true;
                    order.push(to);
                    steps.push(TreeStep { joint, from: l, to, up });
                }
            }
            i += 1;
        }
        steps
    }

    /// `file:line` of a link or joint element, for messages.
    #[must_use]
    pub fn at(&self, line: u32) -> String {
        if line > 0 {
            format!("{}:{}", self.source, line)
        } else {
            self.source.clone()
        }
    }
}

/// 1-based line numbers of byte offsets, from the offsets where lines start
/// (computed once: roxmltree's `text_pos_at` rescans the text from its start
/// at every call, which made loading quadratic in the file's size).
struct LineIndex {
    starts: Vec<usize>,
}

/// The deepest element nesting a URDF may have. A URDF's own structure is
/// four levels deep (`robot/link/visual/geometry/box`); roxmltree's tokenizer
/// recurses once per level and overflows the main thread's stack at about
/// 16,000, so nesting is bounded before it runs.
pub const MAX_XML_DEPTH: usize = 256;

/// Refuse elements nested deeper than [`MAX_XML_DEPTH`], by a streaming
/// (non-recursive) pass of quick-xml in linear time. Syntax errors are left to
/// roxmltree, which reports them with their position.
fn check_nesting(text: &str, source: &str) -> Result<()> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(text);
    let mut depth = 0usize;
    loop {
        match reader.read_event() {
            Ok(Event::Start(_)) => {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    let offset = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX).min(text.len());
                    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
                    return Err(Error::Xml {
                        path: source.to_string(),
                        line: LineIndex::new(&text[..offset]).line(offset.saturating_sub(1)),
                        column: u32::try_from(text[line_start..offset].chars().count()).unwrap_or(u32::MAX),
                        message: format!("elements nested deeper than {MAX_XML_DEPTH} levels"),
                    });
                }
            }
            Ok(Event::End(_)) => depth = depth.saturating_sub(1),
            Ok(Event::Eof) | Err(_) => return Ok(()),
            Ok(_) => {}
        }
    }
}

impl LineIndex {
    fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(text.bytes().enumerate().filter(|&(_, b)| b == b'\n').map(|(i, _)| i + 1));
        LineIndex { starts }
    }

    fn line(&self, offset: usize) -> u32 {
        u32::try_from(self.starts.partition_point(|&s| s <= offset)).unwrap_or(u32::MAX)
    }
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn fmt3(v: &[f64; 3]) -> String {
    format!("({}, {}, {})", v[0], v[1], v[2])
}

/// Check a rotational inertia about the CoM: finite, and either exactly zero (a
/// point mass) or positive definite with principal moments obeying the
/// triangle inequality.
///
/// Deviation from a strict "positive definite" rule: a zero tensor is accepted
/// as a point mass, because Rethink's published model gives its tool-frame
/// links (`left_gripper`, `right_gripper`) mass 1e-4 kg and zero inertia.
pub fn check_inertia(i: &Matrix3<f64>) -> std::result::Result<(), String> {
    if i.iter().any(|x| !x.is_finite()) {
        return Err(format!("inertia has a non-finite entry: {:?}", i.as_slice()));
    }
    if i.iter().all(|&x| x == 0.0) {
        return Ok(());
    }
    let eig = SymmetricEigen::new(*i).eigenvalues;
    let scale = eig.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let tol = INERTIA_TOL * scale;
    let mut e = [eig[0], eig[1], eig[2]];
    e.sort_by(f64::total_cmp);
    if e[0] <= tol {
        return Err(format!(
            "inertia (ixx={}, ixy={}, ixz={}, iyy={}, iyz={}, izz={}) is not positive definite: principal moments {:e}, {:e}, {:e}",
            i[(0, 0)], i[(0, 1)], i[(0, 2)], i[(1, 1)], i[(1, 2)], i[(2, 2)], e[0], e[1], e[2]
        ));
    }
    if e[0] + e[1] < e[2] - tol {
        return Err(format!(
            "inertia violates the triangle inequality: principal moments {:e} + {:e} < {:e}",
            e[0], e[1], e[2]
        ));
    }
    Ok(())
}

/// `file:line` for messages (the file alone when the line is unknown).
fn at(source: &str, line: u32) -> String {
    if line > 0 {
        format!("{source}:{line}")
    } else {
        source.to_string()
    }
}

/// The joints as a tree over the links: each link's parent joint and child joints.
struct Topology {
    parent_joint: Vec<Option<usize>>,
    child_joints: Vec<Vec<usize>>,
}

/// One pass over the `<robot>`'s elements, naming the file and line in every error.
struct Reader<'a> {
    source: &'a str,
    lines: LineIndex,
}

type Node<'a, 'i> = roxmltree::Node<'a, 'i>;

/// The first child element called `tag`.
fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.is_element() && c.tag_name().name() == tag)
}

/// Every child element called `tag`.
fn children<'a, 'i>(node: Node<'a, 'i>, tag: &'a str) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    node.children().filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

/// `n` whitespace-separated numbers of attribute `name` of `node` (`None` if absent).
fn numbers<const N: usize>(node: Node, name: &str) -> std::result::Result<Option<[f64; N]>, String> {
    let Some(text) = node.attribute(name) else { return Ok(None) };
    let mut out = [0.0; N];
    let mut parts = text.split_whitespace();
    for o in &mut out {
        let part =
            parts.next().ok_or_else(|| format!("<{}> {name}=\"{text}\" needs {N} numbers", node.tag_name().name()))?;
        *o = part
            .parse()
            .map_err(|_| format!("<{}> {name}=\"{text}\": '{part}' is not a number", node.tag_name().name()))?;
    }
    if parts.next().is_some() {
        return Err(format!("<{}> {name}=\"{text}\" has more than {N} numbers", node.tag_name().name()));
    }
    Ok(Some(out))
}

/// A required number attribute.
fn number(node: Node, name: &str) -> std::result::Result<f64, String> {
    numbers::<1>(node, name)?
        .map(|[x]| x)
        .ok_or_else(|| format!("<{}> lacks the attribute {name}", node.tag_name().name()))
}

/// Largest length (m), mass (kg) and rotational inertia (kg·m²) a URDF may
/// state: beyond them squares and products overflow in the dynamics, and no
/// robot is that large.
pub const MAX_LENGTH: f64 = 1e6;
/// See [`MAX_LENGTH`].
pub const MAX_MASS: f64 = 1e9;
/// See [`MAX_LENGTH`].
pub const MAX_INERTIA: f64 = 1e12;

/// An `<origin xyz rpy>` child (identity if absent; each attribute defaults to zeros).
fn origin(node: Node) -> std::result::Result<([f64; 3], [f64; 3]), String> {
    let Some(o) = child(node, "origin") else { return Ok(([0.0; 3], [0.0; 3])) };
    let (xyz, rpy) = (numbers::<3>(o, "xyz")?.unwrap_or([0.0; 3]), numbers::<3>(o, "rpy")?.unwrap_or([0.0; 3]));
    if !finite3(&xyz) || !finite3(&rpy) {
        return Err(format!("{} origin is not finite: xyz {} rpy {}", node.tag_name().name(), fmt3(&xyz), fmt3(&rpy)));
    }
    if xyz.iter().chain(&rpy).any(|x| x.abs() > MAX_LENGTH) {
        return Err(format!(
            "{} origin xyz {} rpy {} is beyond ±{MAX_LENGTH:e} (m, rad)",
            node.tag_name().name(),
            fmt3(&xyz),
            fmt3(&rpy)
        ));
    }
    Ok((xyz, rpy))
}

/// A required `<tag attr="...">` child's attribute, as text.
fn named<'a>(node: Node<'a, '_>, tag: &str, attr: &str) -> std::result::Result<&'a str, String> {
    child(node, tag).and_then(|c| c.attribute(attr)).ok_or_else(|| format!("lacks <{tag} {attr}=\"...\"/>"))
}

impl Reader<'_> {
    fn at(&self, node: Node) -> String {
        at(self.source, self.lines.line(node.range().start))
    }

    /// Top-level `<material name>` colours.
    fn materials(&self, elements: &[Node]) -> Result<HashMap<String, [f64; 4]>> {
        let mut out = HashMap::new();
        for m in elements.iter().filter(|n| n.tag_name().name() == "material") {
            let bad = |reason: String| Error::Urdf { path: self.at(*m), message: format!("material: {reason}") };
            if let (Some(name), Some(c)) = (m.attribute("name"), child(*m, "color")) {
                if let Some(rgba) = numbers::<4>(c, "rgba").map_err(bad)? {
                    out.insert(name.to_string(), rgba);
                }
            }
        }
        Ok(out)
    }

    fn links(
        &self,
        elements: &[Node],
        materials: &HashMap<String, [f64; 4]>,
    ) -> Result<(Vec<Link>, HashMap<String, usize>)> {
        let mut links = Vec::new();
        let mut link_index = HashMap::new();
        for node in elements.iter().filter(|n| n.tag_name().name() == "link") {
            let line = self.lines.line(node.range().start);
            let name = node.attribute("name").unwrap_or("");
            let bad = |reason: String| Error::InvalidLink { at: at(self.source, line), link: name.to_string(), reason };
            if name.is_empty() {
                return Err(bad("empty name".into()));
            }
            let (inertia, inertia_fault) = match child(*node, "inertial") {
                Some(i) => link_inertia(i).map_err(bad)?,
                None => (SpatialInertia::ZERO, None),
            };
            let mut visuals = Vec::new();
            for v in children(*node, "visual") {
                let rgba = match child(v, "material") {
                    Some(m) => match child(m, "color") {
                        Some(c) => numbers::<4>(c, "rgba").map_err(bad)?,
                        None => m.attribute("name").and_then(|n| materials.get(n).copied()),
                    },
                    None => None,
                };
                visuals.push(shape(v, rgba).map_err(bad)?);
            }
            let collisions = children(*node, "collision")
                .map(|c| shape(c, None))
                .collect::<std::result::Result<_, _>>()
                .map_err(bad)?;
            if link_index.insert(name.to_string(), links.len()).is_some() {
                return Err(bad("defined twice".into()));
            }
            links.push(Link { name: name.to_string(), inertia, inertia_fault, visuals, collisions, line });
        }
        if links.is_empty() {
            return Err(Error::InvalidTree { path: self.source.into(), reason: "the URDF has no links".into() });
        }
        Ok((links, link_index))
    }

    fn joints(&self, elements: &[Node], link_index: &HashMap<String, usize>, n_links: usize) -> Result<Joints> {
        let mut joints: Vec<Joint> = Vec::new();
        let mut joint_index = HashMap::new();
        let mut topology = Topology { parent_joint: vec![None; n_links], child_joints: vec![Vec::new(); n_links] };
        for node in elements.iter().filter(|n| n.tag_name().name() == "joint") {
            let line = self.lines.line(node.range().start);
            let name = node.attribute("name").unwrap_or("");
            let bad =
                |reason: String| Error::InvalidJoint { at: at(self.source, line), joint: name.to_string(), reason };
            if name.is_empty() {
                return Err(bad("empty name".into()));
            }
            let kind = match node.attribute("type").unwrap_or("") {
                "fixed" => JointKind::Fixed,
                "revolute" => JointKind::Revolute,
                "continuous" => JointKind::Continuous,
                "prismatic" => JointKind::Prismatic,
                "floating" => JointKind::Floating,
                "planar" => JointKind::Planar,
                "spherical" => return Err(bad("spherical joints are not supported".into())),
                other => return Err(bad(format!("type \"{other}\" is not a URDF joint type"))),
            };
            let parent_name = named(*node, "parent", "link").map_err(bad)?;
            let child_name = named(*node, "child", "link").map_err(bad)?;
            let parent = *link_index
                .get(parent_name)
                .ok_or_else(|| bad(format!("parent link '{parent_name}' does not exist")))?;
            let child_link =
                *link_index.get(child_name).ok_or_else(|| bad(format!("child link '{child_name}' does not exist")))?;
            if parent == child_link {
                return Err(bad(format!("parent and child are the same link '{parent_name}'")));
            }
            if let Some(prev) = topology.parent_joint[child_link] {
                return Err(bad(format!(
                    "link '{child_name}' already has parent joint '{}': a link may have only one parent",
                    joints[prev].name
                )));
            }
            let (xyz, rpy) = origin(*node).map_err(bad)?;
            let raw_axis = match child(*node, "axis") {
                Some(a) => numbers::<3>(a, "xyz").map_err(bad)?.unwrap_or([1.0, 0.0, 0.0]),
                None => [1.0, 0.0, 0.0],
            };
            let axis = joint_axis(kind, &raw_axis).map_err(bad)?;
            let limit = joint_limit(kind, child(*node, "limit")).map_err(bad)?;
            let damping = match child(*node, "dynamics") {
                Some(d) => numbers::<1>(d, "damping").map_err(bad)?.map_or(0.0, |[x]| x),
                None => 0.0,
            };
            if !damping.is_finite() || damping < 0.0 {
                return Err(bad(format!("damping must be finite and non-negative, got {damping:?}")));
            }
            let mimic = match child(*node, "mimic") {
                Some(m) => {
                    let master = m.attribute("joint").ok_or_else(|| bad("<mimic> lacks joint=\"...\"".into()))?;
                    let mult = numbers::<1>(m, "multiplier").map_err(bad)?.map_or(1.0, |[x]| x);
                    let off = numbers::<1>(m, "offset").map_err(bad)?.map_or(0.0, |[x]| x);
                    if !mult.is_finite() || !off.is_finite() {
                        return Err(bad(format!("mimic multiplier {mult} or offset {off} is not finite")));
                    }
                    Some((master.to_string(), mult, off))
                }
                None => None,
            };
            let id = joints.len();
            if joint_index.insert(name.to_string(), id).is_some() {
                return Err(bad("defined twice".into()));
            }
            topology.parent_joint[child_link] = Some(id);
            topology.child_joints[parent].push(id);
            joints.push(Joint {
                name: name.to_string(),
                kind,
                parent,
                child: child_link,
                origin: pose_from_xyz_rpy(xyz, rpy),
                axis,
                limit,
                damping,
                mimic,
                line,
            });
        }
        for j in &joints {
            if let Some((master, _, _)) = &j.mimic {
                if !joint_index.contains_key(master) {
                    return Err(Error::InvalidJoint {
                        at: at(self.source, j.line),
                        joint: j.name.clone(),
                        reason: format!("mimics unknown joint '{master}'"),
                    });
                }
            }
        }
        Ok((joints, joint_index, topology))
    }
}

type Joints = (Vec<Joint>, HashMap<String, usize>, Topology);

/// A link's `<inertial>` as a spatial inertia in the link frame, and what is
/// physically inconsistent about it (`None` when nothing). Mass 0 with zero
/// inertia is a massless frame link, as makers write them (Panda's
/// `panda_link8`, UR's `ee_link`): [`SpatialInertia::ZERO`]. Numbers that are
/// not finite, a negative mass and values beyond the bounds are errors; an
/// inconsistent rotational inertia is kept with its fault, because only the
/// chain's moving bodies need a positive-definite one ([`crate::model::Chain::new`]):
/// makers' files carry such links off the arm (antennas on a mobile base).
fn link_inertia(node: Node) -> std::result::Result<(SpatialInertia, Option<String>), String> {
    let mass = child(node, "mass").ok_or("<inertial> lacks <mass value=\"...\"/>")?;
    let m = number(mass, "value")?;
    let t = child(node, "inertia").ok_or("<inertial> lacks <inertia .../>")?;
    let [ixx, ixy, ixz, iyy, iyz, izz] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].map(|k| number(t, k));
    let (ixx, ixy, ixz, iyy, iyz, izz) = (ixx?, ixy?, ixz?, iyy?, iyz?, izz?);
    let i = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    if i.iter().any(|x| !x.is_finite()) {
        return Err(format!("inertia has a non-finite entry: {:?}", i.as_slice()));
    }
    if m == 0.0 {
        if i.iter().any(|x| *x != 0.0) {
            let fault = format!(
                "mass is 0 but the inertia is not (ixx={ixx}, iyy={iyy}, izz={izz}): a massless link has no rotational inertia"
            );
            return Ok((SpatialInertia::ZERO, Some(fault)));
        }
        return Ok((SpatialInertia::ZERO, None));
    }
    if !m.is_finite() || m < 0.0 {
        return Err(format!("mass must be positive (or 0 for a massless frame) and finite, got {m:?}"));
    }
    let (xyz, rpy) = origin(node).map_err(|_| {
        let o = child(node, "origin");
        let f = |k| o.and_then(|o| numbers::<3>(o, k).ok().flatten()).unwrap_or([0.0; 3]);
        format!("inertial origin is not finite: xyz {} rpy {}", fmt3(&f("xyz")), fmt3(&f("rpy")))
    })?;
    if m > MAX_MASS || i.iter().any(|x| x.abs() > MAX_INERTIA) {
        return Err(format!("mass {m} kg or inertia beyond {MAX_MASS:e} kg / {MAX_INERTIA:e} kg·m²"));
    }
    let fault = check_inertia(&i).err();
    // The inertial frame may be rotated (rpy): express I_com in the link frame.
    Ok((SpatialInertia::from_com(m, Vector3::zeros(), i).to_parent(&pose_from_xyz_rpy(xyz, rpy)), fault))
}

/// A `<visual>` or `<collision>`: its origin and geometry.
fn shape(node: Node, rgba: Option<[f64; 4]>) -> std::result::Result<Shape, String> {
    let (xyz, rpy) =
        origin(node).map_err(|e| e.replace(&format!("{} origin", node.tag_name().name()), "shape origin"))?;
    let g = child(node, "geometry").ok_or_else(|| format!("<{}> lacks <geometry>", node.tag_name().name()))?;
    let kind = g.children().find(roxmltree::Node::is_element).ok_or("<geometry> is empty")?;
    let geometry = match kind.tag_name().name() {
        "box" => {
            Geometry::Box { size: Vector3::from(numbers::<3>(kind, "size")?.ok_or("<box> lacks the attribute size")?) }
        }
        "cylinder" | "capsule" => {
            Geometry::Cylinder { radius: number(kind, "radius")?, length: number(kind, "length")? }
        }
        "sphere" => Geometry::Sphere { radius: number(kind, "radius")? },
        "mesh" => Geometry::Mesh {
            filename: kind.attribute("filename").ok_or("<mesh> lacks the attribute filename")?.to_string(),
            scale: Vector3::from(numbers::<3>(kind, "scale")?.unwrap_or([1.0; 3])),
        },
        other => return Err(format!("<geometry> holds <{other}>, not a box, cylinder, capsule, sphere or mesh")),
    };
    let ok = |x: f64| x.is_finite() && (0.0..=MAX_LENGTH).contains(&x);
    let dims_ok = match &geometry {
        Geometry::Box { size } => size.iter().all(|x| ok(*x)),
        Geometry::Cylinder { radius, length } => ok(*radius) && ok(*length),
        Geometry::Sphere { radius } => ok(*radius),
        Geometry::Mesh { scale, .. } => scale.iter().all(|x| x.is_finite() && *x != 0.0 && x.abs() <= MAX_LENGTH),
    };
    if !dims_ok {
        return Err(format!("geometry has a negative or non-finite size: {geometry:?}"));
    }
    Ok(Shape { origin: pose_from_xyz_rpy(xyz, rpy), geometry, rgba })
}

/// A joint's `<limit>`: required for revolute and prismatic joints (with at
/// least `velocity`; `lower`, `upper` and `effort` default to 0), optional otherwise.
fn joint_limit(kind: JointKind, node: Option<Node>) -> std::result::Result<Option<JointLimit>, String> {
    let Some(l) = node else {
        if matches!(kind, JointKind::Revolute | JointKind::Prismatic) {
            return Err(format!("a {kind:?} joint needs a <limit> element").to_lowercase());
        }
        return Ok(None);
    };
    let get = |k: &str| -> std::result::Result<f64, String> { Ok(numbers::<1>(l, k)?.map_or(0.0, |[x]| x)) };
    let (lower, upper, effort) = (get("lower")?, get("upper")?, get("effort")?);
    let velocity = number(l, "velocity")?;
    for (field, value) in [("lower", lower), ("upper", upper), ("effort", effort), ("velocity", velocity)] {
        if !value.is_finite() {
            return Err(format!("limit {field} is not finite: {value}"));
        }
    }
    if lower > upper {
        return Err(format!("lower limit {lower} is above upper limit {upper}"));
    }
    if effort < 0.0 || velocity < 0.0 {
        return Err(format!("effort {effort} and velocity {velocity} limits must not be negative"));
    }
    Ok(Some(JointLimit { lower, upper, effort, velocity }))
}

/// A joint's unit axis (any axis for a fixed joint; a moving one needs a non-zero axis).
fn joint_axis(kind: JointKind, raw: &[f64; 3]) -> std::result::Result<Unit<Vector3<f64>>, String> {
    let axis = Vector3::from(*raw);
    if !axis.iter().all(|x| x.is_finite()) {
        return Err(format!("axis is not finite: {}", fmt3(raw)));
    }
    if axis.norm() < 1e-12 {
        if kind != JointKind::Fixed {
            return Err(format!("axis is zero: {}", fmt3(raw)));
        }
        return Ok(Vector3::z_axis());
    }
    Ok(Unit::new_normalize(axis))
}

/// The one root link, and every link reachable from it (no cycles).
fn find_root(links: &[Link], joints: &[Joint], topology: &Topology, source: &str) -> Result<usize> {
    let roots: Vec<usize> = (0..links.len()).filter(|&l| topology.parent_joint[l].is_none()).collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(Error::InvalidTree {
                path: source.into(),
                reason: "no root link: the joints form a cycle".into(),
            })
        }
        many => {
            let names: Vec<&str> = many.iter().map(|&l| links[l].name.as_str()).collect();
            return Err(Error::InvalidTree {
                path: source.into(),
                reason: format!(
                    "{} root links (links without a parent joint): {}; exactly one is required",
                    many.len(),
                    names.join(", ")
                ),
            });
        }
    };
    // With one root and at most one parent per link, a link unreachable from the root lies on a cycle.
    let mut seen = vec![false; links.len()];
    let mut stack = vec![root];
    while let Some(l) = stack.pop() {
        seen[l] = true;
        stack.extend(topology.child_joints[l].iter().map(|&j| joints[j].child));
    }
    if let Some(l) = seen.iter().position(|s| !s) {
        return Err(Error::InvalidTree {
            path: source.into(),
            reason: format!(
                "link '{}' is on a cycle of joints (not reachable from root '{}')",
                links[l].name, links[root].name
            ),
        });
    }
    Ok(root)
}
