//! A serial kinematic chain cut from a [`RobotTree`]: the coordinates are the
//! revolute, continuous and prismatic joints on the path from a base link to
//! a tip frame; every other movable joint is locked at a configured value (default
//! 0, mimic joints follow their master); links joined by fixed or locked joints
//! are merged into one rigid body with their composite inertia. Baxter's arm,
//! ~20 URDF links from `base` to `left_gripper`, becomes 7 bodies.
//!
//! Body `i` moves with coordinate `q[i]`. Its frame is the child link frame of
//! joint `i`; `parent_from_joint` places the joint frame in the parent body's
//! frame (or the base link's frame for the first body), and the joint turns
//! about `axis` (in the body frame) by `q[i]` rad, or slides along it by `q[i]` m.

use std::collections::HashMap;

use nalgebra::{Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::model::urdf::{check_inertia, JointKind, JointLimit, RobotTree};
use crate::spatial::{Force, Motion, Pose, SpatialInertia};

/// Standard gravity in the base frame (m/s²).
pub const STANDARD_GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// [`STANDARD_GRAVITY`] when `on`, else zero.
#[must_use]
pub fn gravity_if(on: bool) -> Vector3<f64> {
    if on {
        STANDARD_GRAVITY
    } else {
        Vector3::zeros()
    }
}

/// One moving body of the chain.
#[derive(Clone, Debug)]
pub struct Body {
    /// Name of the URDF joint that moves it.
    pub joint_name: String,
    /// Parent body (`None`: the base).
    pub parent: Option<usize>,
    /// Joint frame in the parent body's frame at `q = 0`.
    pub parent_from_joint: Pose,
    /// Joint type: `Revolute`, `Continuous` (rotation) or `Prismatic` (translation).
    pub kind: JointKind,
    /// Rotation or translation axis in the body frame (unit).
    pub axis: Vector3<f64>,
    /// Composite inertia of the merged links, in the body frame.
    pub inertia: SpatialInertia,
    /// Limits; continuous joints get ±∞ position limits.
    pub limit: JointLimit,
    /// Viscous damping from the URDF (used only when [`Chain::joint_damping`] is on).
    pub damping: f64,
    /// URDF links merged into this body.
    pub links: Vec<String>,
}

impl Body {
    /// Whether the joint translates along its axis (else it rotates about it).
    #[must_use]
    #[inline]
    pub fn is_prismatic(&self) -> bool {
        self.kind == JointKind::Prismatic
    }

    /// The joint's motion subspace `S` in the body frame: `[0; axis]` for a
    /// revolute joint, `[axis; 0]` for a prismatic one (`[linear; angular]`).
    #[must_use]
    #[inline]
    pub fn motion_subspace(&self) -> Motion {
        if self.is_prismatic() {
            Motion::new(self.axis, Vector3::zeros())
        } else {
            Motion::new(Vector3::zeros(), self.axis)
        }
    }

    /// `Sᵀ f`: the generalised force of a body-frame wrench on this joint
    /// (torque about the axis, or force along it).
    #[must_use]
    #[inline]
    pub fn project(&self, f: &Force) -> f64 {
        if self.is_prismatic() {
            self.axis.dot(&f.linear)
        } else {
            self.axis.dot(&f.angular)
        }
    }
}

/// A named frame rigidly attached to a body (or to the base).
#[derive(Clone, Debug)]
pub struct Frame {
    /// The URDF link's name (or `payload`).
    pub name: String,
    /// `None`: fixed to the base link.
    pub body: Option<usize>,
    /// The frame in its body's frame (or in the base link's frame).
    pub body_from_frame: Pose,
}

/// A rigid payload (the grasped object) fixed to a frame of the chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Payload {
    /// Frame it is attached to.
    pub frame: String,
    /// Pose of the payload's CoM frame in that frame.
    pub frame_from_com: Pose,
    /// Mass (kg).
    pub mass: f64,
    /// Rotational inertia about the CoM, in the CoM frame.
    pub inertia_com: Matrix3<f64>,
}

impl Payload {
    /// A uniform solid box of edge lengths `size` whose centre frame is `frame_from_com`.
    #[must_use]
    pub fn uniform_box(frame: &str, frame_from_com: Pose, mass: f64, size: Vector3<f64>) -> Self {
        Payload {
            frame: frame.to_string(),
            frame_from_com,
            mass,
            inertia_com: SpatialInertia::uniform_box(mass, size).inertia_com(),
        }
    }
}

/// Options for [`Chain::new`].
#[derive(Clone, Debug, Default)]
pub struct ChainOptions {
    /// Values of locked joints by name (rad or m); absent ones are 0 (clamped into
    /// their limits), mimic joints follow their master.
    pub locked: HashMap<String, f64>,
}

/// The immutable model the analytic algorithms run on.
#[derive(Clone, Debug)]
pub struct Chain {
    /// The moving bodies, parents before children.
    pub bodies: Vec<Body>,
    /// Every link of the tree as a frame, and added ones (`payload`).
    pub frames: Vec<Frame>,
    frame_index: HashMap<String, usize>,
    /// Gravity in the base frame; default [`STANDARD_GRAVITY`], zero for "gravity off".
    pub gravity: Vector3<f64>,
    /// Add `damping·v` to inverse dynamics (default off).
    pub joint_damping: bool,
    /// The base link.
    pub base_link: String,
    /// The tip frame.
    pub tip_frame: String,
    /// Where the model came from, for messages.
    pub source: String,
    /// Links of the tree with an inconsistent inertia that no moving body
    /// carries (off the arm, or fixed to the base), each named with its file,
    /// line and fault: their inertia is not used.
    pub warnings: Vec<String>,
}

/// The motion of a joint of `kind` about/along `axis` by `value` (rad or m).
#[must_use]
pub fn joint_motion(kind: JointKind, axis: &Unit<Vector3<f64>>, value: f64) -> Pose {
    match kind {
        JointKind::Revolute | JointKind::Continuous => {
            Pose::from_parts(Translation3::identity(), nalgebra::Rotation3::from_axis_angle(axis, value))
        }
        JointKind::Prismatic => {
            Pose::from_parts(Translation3::from(axis.into_inner() * value), nalgebra::Rotation3::identity())
        }
        JointKind::Fixed | JointKind::Floating | JointKind::Planar => Pose::identity(),
    }
}

impl Chain {
    /// Cut the chain `base -> tip` out of `tree`.
    pub fn new(tree: &RobotTree, base: &str, tip: &str, options: &ChainOptions) -> Result<Chain> {
        let cut = Cut { tree, base, tip, options };
        let base_id =
            tree.link_id(base).ok_or_else(|| Error::UnknownFrame { path: tree.source.clone(), name: base.into() })?;
        let tip_id =
            tree.link_id(tip).ok_or_else(|| Error::UnknownFrame { path: tree.source.clone(), name: tip.into() })?;
        for name in options.locked.keys() {
            if tree.joint_id(name).is_none() {
                return Err(Error::UnknownJoint { path: tree.source.clone(), name: name.clone() });
            }
        }
        let path = cut.path(base_id, tip_id)?;
        let coordinate = cut.coordinates(&path)?;
        let (owner, placement) = cut.owners_and_placements(&coordinate, base_id)?;
        let mut bodies = cut.bodies(&path, &coordinate, &owner, &placement);
        if bodies.is_empty() {
            return Err(cut.err("no moving joint (revolute, continuous or prismatic) between them".into()));
        }
        let mut frames = Vec::with_capacity(tree.links.len());
        let mut frame_index = HashMap::with_capacity(tree.links.len());
        let (mut faults, mut warnings) = (Vec::new(), Vec::new());
        let mut faulty = vec![false; bodies.len()];
        for (l, link) in tree.links.iter().enumerate() {
            if let Some(fault) = &link.inertia_fault {
                let named = format!("{}: link '{}': {fault}", tree.at(link.line), link.name);
                match owner[l] {
                    Some(k) => {
                        faulty[k] = true;
                        faults.push(format!("{named} (moved by joint '{}')", bodies[k].joint_name));
                    }
                    None => {
                        warnings.push(format!("{named}; it is fixed to the base '{base}', its inertia is not used"))
                    }
                }
            }
            if let Some(k) = owner[l] {
                bodies[k].inertia += link.inertia.to_parent(&placement[l]);
                bodies[k].links.push(link.name.clone());
            }
            frame_index.insert(link.name.clone(), frames.len());
            frames.push(Frame { name: link.name.clone(), body: owner[l], body_from_frame: placement[l] });
        }
        cut.check_bodies(&bodies, &faulty, faults)?;
        Ok(Chain {
            bodies,
            frames,
            frame_index,
            gravity: STANDARD_GRAVITY,
            joint_damping: false,
            base_link: base.to_string(),
            tip_frame: tip.to_string(),
            source: tree.source.clone(),
            warnings,
        })
    }

    /// Print [`Chain::warnings`] to stderr, one line each.
    pub fn print_warnings(&self) {
        for w in &self.warnings {
            eprintln!("postgrasp: warning: {w}");
        }
    }

    /// Number of coordinates (= bodies).
    #[must_use]
    pub fn nv(&self) -> usize {
        self.bodies.len()
    }

    /// Index of a frame by name.
    pub fn frame_id(&self, name: &str) -> Result<usize> {
        self.frame_index
            .get(name)
            .copied()
            .ok_or_else(|| Error::UnknownFrame { path: self.source.clone(), name: name.into() })
    }

    /// Names of the coordinates' joints, in order.
    #[must_use]
    pub fn joint_names(&self) -> Vec<&str> {
        self.bodies.iter().map(|b| b.joint_name.as_str()).collect()
    }

    /// A copy with gravity set (base frame, m/s²).
    #[must_use]
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Chain {
        self.gravity = gravity;
        self
    }

    /// A copy with joint damping in inverse dynamics on or off.
    #[must_use]
    pub fn with_joint_damping(mut self, on: bool) -> Chain {
        self.joint_damping = on;
        self
    }

    /// A copy with a frame `name` fixed at `parent_from_frame` in the frame
    /// `parent` (a tool centre point beyond the URDF's flange). An error names
    /// a parent the chain lacks or a name it already has.
    pub fn with_frame(&self, name: &str, parent: &str, parent_from_frame: Pose) -> Result<Chain> {
        let p = &self.frames[self.frame_id(parent)?];
        if self.frame_index.contains_key(name) {
            return Err(Error::InvalidChain {
                path: self.source.clone(),
                base: self.base_link.clone(),
                tip: self.tip_frame.clone(),
                reason: format!("a frame named '{name}' exists already"),
            });
        }
        let frame = Frame { name: name.into(), body: p.body, body_from_frame: p.body_from_frame * parent_from_frame };
        let mut out = self.clone();
        out.frame_index.insert(name.into(), out.frames.len());
        out.frames.push(frame);
        Ok(out)
    }

    /// A copy of this chain carrying `payload`: its inertia is added to the body
    /// its frame is on, and its CoM becomes a frame named `payload`.
    pub fn with_payload(&self, payload: &Payload) -> Result<Chain> {
        self.carrying(payload, Some("payload"))
    }

    /// A copy of this chain carrying `load` (a hand the URDF lacks) without a
    /// frame for its CoM: the arm's own mass, not the held object's.
    pub fn with_load(&self, load: &Payload) -> Result<Chain> {
        self.carrying(load, None)
    }

    fn carrying(&self, payload: &Payload, com_frame: Option<&str>) -> Result<Chain> {
        let bad = |reason: String| Error::InvalidPayload { reason };
        if !payload.mass.is_finite() || payload.mass <= 0.0 {
            return Err(bad(format!("mass must be positive and finite, got {:?}", payload.mass)));
        }
        check_inertia(&payload.inertia_com).map_err(bad)?;
        if payload.frame_from_com.translation.vector.iter().any(|x| !x.is_finite()) {
            return Err(bad(format!(
                "offset is not finite: {:?}",
                payload.frame_from_com.translation.vector.as_slice()
            )));
        }
        let f = &self.frames[self.frame_id(&payload.frame)?];
        let Some(body) = f.body else {
            return Err(bad(format!(
                "frame '{}' is fixed to the base '{}', a payload there has no effect",
                payload.frame, self.base_link
            )));
        };
        let body_from_com = f.body_from_frame * payload.frame_from_com;
        let mut out = self.clone();
        out.bodies[body].inertia +=
            SpatialInertia::from_com(payload.mass, Vector3::zeros(), payload.inertia_com).to_parent(&body_from_com);
        if let Some(name) = com_frame {
            out.frame_index.insert(name.into(), out.frames.len());
            out.frames.push(Frame { name: name.into(), body: Some(body), body_from_frame: body_from_com });
        }
        Ok(out)
    }

    /// A copy without the inertia of `link` and every link below it in `tree`
    /// (the tree this chain was cut from), and that inertia, expressed in the
    /// frame of the body that carried it: for links simulated as bodies of their
    /// own (a gripper's fingers). An error names a link that is not in the tree
    /// or is not carried by a moving body of the chain.
    pub fn without_subtree(&self, tree: &RobotTree, link: &str) -> Result<(Chain, usize, SpatialInertia)> {
        let top =
            tree.link_id(link).ok_or_else(|| Error::UnknownFrame { path: tree.source.clone(), name: link.into() })?;
        let f = &self.frames[self.frame_id(link)?];
        let Some(body) = f.body else {
            return Err(Error::InvalidPayload {
                reason: format!("link '{link}' is fixed to the base '{}', not carried by the arm", self.base_link),
            });
        };
        let mut out = self.clone();
        let mut removed = SpatialInertia::ZERO;
        let mut stack = vec![top];
        let mut guard = 0usize;
        while let Some(l) = stack.pop() {
            guard += 1;
            if guard > tree.links.len() {
                break;
            }
            let frame = &self.frames[self.frame_id(&tree.links[l].name)?];
            if frame.body == Some(body) {
                let part = tree.links[l].inertia.to_parent(&frame.body_from_frame);
                removed += part;
                let b = &mut out.bodies[body].inertia;
                *b = SpatialInertia {
                    mass: b.mass - part.mass,
                    first_moment: b.first_moment - part.first_moment,
                    inertia_origin: b.inertia_origin - part.inertia_origin,
                };
                out.bodies[body].links.retain(|n| n != &tree.links[l].name);
            }
            stack.extend(tree.child_joints(l).iter().map(|&j| tree.joints[j].child));
        }
        Ok((out, body, removed))
    }

    /// The smallest distance of `q` to a position limit over the joints, and
    /// the joint where it occurs (the first on ties); negative when a joint is
    /// outside its range, +∞ for a chain of continuous joints.
    #[must_use]
    pub fn limit_margin(&self, q: &[f64]) -> (f64, usize) {
        let mut margin = (f64::INFINITY, 0usize);
        for (i, (b, &x)) in self.bodies.iter().zip(q).enumerate() {
            let d = b.limit.position_margin(x);
            if d < margin.0 {
                margin = (d, i);
            }
        }
        margin
    }

    /// The first joint whose value violates its limit of `kind`: a position
    /// outside `[lower, upper]`, or a velocity or effort whose magnitude exceeds
    /// the URDF limit by more than 1e-9 relative (limits ≤ 0 mean none).
    #[must_use]
    pub fn first_violation(&self, kind: LimitKind, values: &[f64]) -> Option<usize> {
        self.bodies.iter().zip(values).position(|(b, &x)| match kind {
            LimitKind::Position => b.limit.position_margin(x) < 0.0,
            LimitKind::Velocity => exceeds(x, b.limit.velocity),
            LimitKind::Effort => exceeds(x, b.limit.effort),
        })
    }

    /// Check that a configuration has the right length and is within limits;
    /// the error names the joint and value.
    pub fn check_configuration(&self, q: &[f64]) -> std::result::Result<(), String> {
        if q.len() != self.nv() {
            return Err(format!("expected {} joint values, got {}", self.nv(), q.len()));
        }
        for (b, &x) in self.bodies.iter().zip(q) {
            if !x.is_finite() {
                return Err(format!("joint {} = {x} is not finite", b.joint_name));
            }
        }
        Ok(())
    }
}

/// The steps of [`Chain::new`].
struct Cut<'a> {
    tree: &'a RobotTree,
    base: &'a str,
    tip: &'a str,
    options: &'a ChainOptions,
}

impl Cut<'_> {
    fn err(&self, reason: String) -> Error {
        Error::InvalidChain { path: self.tree.source.clone(), base: self.base.into(), tip: self.tip.into(), reason }
    }

    /// The joints from the base down to the tip.
    fn path(&self, base_id: usize, tip_id: usize) -> Result<Vec<usize>> {
        let tree = self.tree;
        let mut path = Vec::new();
        let mut l = tip_id;
        while l != base_id {
            let j = tree
                .parent_joint(l)
                .ok_or_else(|| self.err(format!("'{}' is not an ancestor of '{}'", self.base, self.tip)))?;
            path.push(j);
            l = tree.joints[j].parent;
        }
        path.reverse();
        Ok(path)
    }

    /// Coordinate index of every joint on the path that moves (`None`: locked or fixed).
    fn coordinates(&self, path: &[usize]) -> Result<Vec<Option<usize>>> {
        let tree = self.tree;
        let mut coordinate = vec![None; tree.joints.len()];
        for (k, &j) in path
            .iter()
            .filter(|&&j| {
                matches!(tree.joints[j].kind, JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic)
            })
            .enumerate()
        {
            coordinate[j] = Some(k);
        }
        for &j in path {
            let joint = &tree.joints[j];
            if matches!(joint.kind, JointKind::Floating | JointKind::Planar) {
                return Err(Error::InvalidJoint {
                    at: tree.at(joint.line),
                    joint: joint.name.clone(),
                    reason: format!("{:?} joints cannot be part of a chain", joint.kind).to_lowercase(),
                });
            }
        }
        Ok(coordinate)
    }

    /// The value a locked joint is held at: the configured one (which must lie
    /// within its limits), else its mimic master's (master · multiplier +
    /// offset), else 0; an unconfigured value outside the joint's limits is
    /// clamped into them (the Panda's joint 4 does not reach 0).
    fn locked_value(&self, j: usize) -> Result<f64> {
        let joint = &self.tree.joints[j];
        let locked = &self.options.locked;
        let bad =
            |reason: String| Error::InvalidJoint { at: self.tree.at(joint.line), joint: joint.name.clone(), reason };
        let range = joint.limit.filter(|_| joint.kind != JointKind::Continuous).map(|l| (l.lower, l.upper));
        let value = match (locked.get(&joint.name), &joint.mimic) {
            (Some(v), _) => {
                if let Some((lo, hi)) = range {
                    if !(lo - 1e-12..=hi + 1e-12).contains(v) {
                        return Err(bad(format!("locked at {v}, outside its limits [{lo}, {hi}]")));
                    }
                }
                *v
            }
            (None, mimic) => {
                let v = match mimic {
                    Some((master, mult, off)) => locked.get(master).copied().unwrap_or(0.0) * mult + off,
                    None => 0.0,
                };
                range.map_or(v, |(lo, hi)| v.clamp(lo, hi))
            }
        };
        if !value.is_finite() {
            return Err(bad(format!("locked value {value} is not finite")));
        }
        Ok(value)
    }

    /// The body that carries every link (`None`: the base) and the link's
    /// placement in that body's frame (for base-carried links: in the base link's frame).
    fn owners_and_placements(
        &self,
        coordinate: &[Option<usize>],
        base_id: usize,
    ) -> Result<(Vec<Option<usize>>, Vec<Pose>)> {
        let tree = self.tree;
        let n_links = tree.links.len();
        let mut owner: Vec<Option<usize>> = vec![None; n_links];
        let mut placement = vec![Pose::identity(); n_links];
        let mut stack = vec![tree.root];
        while let Some(l) = stack.pop() {
            for &j in tree.child_joints(l) {
                let joint = &tree.joints[j];
                let c = joint.child;
                if let Some(k) = coordinate[j] {
                    owner[c] = Some(k);
                    placement[c] = Pose::identity();
                } else {
                    owner[c] = owner[l];
                    placement[c] =
                        placement[l] * joint.origin * joint_motion(joint.kind, &joint.axis, self.locked_value(j)?);
                }
                stack.push(c);
            }
        }
        // Base-carried links were placed in the root link's frame: re-base them.
        let base_from_root = placement[base_id].inverse();
        for l in 0..n_links {
            if owner[l].is_none() {
                placement[l] = base_from_root * placement[l];
            }
        }
        Ok((owner, placement))
    }

    /// One body per coordinate, without inertia yet (the links add theirs).
    fn bodies(
        &self,
        path: &[usize],
        coordinate: &[Option<usize>],
        owner: &[Option<usize>],
        placement: &[Pose],
    ) -> Vec<Body> {
        let tree = self.tree;
        path.iter()
            .filter(|&&j| coordinate[j].is_some())
            .map(|&j| {
                let joint = &tree.joints[j];
                let limit = joint.limit.unwrap_or(JointLimit {
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                    effort: f64::INFINITY,
                    velocity: f64::INFINITY,
                });
                let limit = if joint.kind == JointKind::Continuous {
                    JointLimit { lower: f64::NEG_INFINITY, upper: f64::INFINITY, ..limit }
                } else {
                    limit
                };
                Body {
                    joint_name: joint.name.clone(),
                    parent: owner[joint.parent],
                    parent_from_joint: placement[joint.parent] * joint.origin,
                    kind: joint.kind,
                    axis: joint.axis.into_inner(),
                    inertia: SpatialInertia::ZERO,
                    limit,
                    damping: joint.damping,
                    links: Vec::new(),
                }
            })
            .collect()
    }

    /// Every moving body must have a positive-definite spatial inertia: then kinetic energy
    /// vanishes only for v = 0, so M(q) is positive definite at every q (crba, op_space rely on it).
    /// Every fault is reported at once (`faults`: the inconsistent links the bodies carry, the
    /// `faulty` bodies not checked again), at most [`MAX_CHAIN_FAULTS`] of them named.
    fn check_bodies(&self, bodies: &[Body], faulty: &[bool], mut faults: Vec<String>) -> Result<()> {
        for (b, _) in bodies.iter().zip(faulty).filter(|(_, &f)| !f) {
            if b.inertia.mass <= 0.0
                || check_inertia(&b.inertia.inertia_com()).is_err()
                || b.inertia.inertia_com().iter().all(|&x| x == 0.0)
            {
                faults.push(format!(
                    "the body moved by joint '{}' (links {}) has mass {:e} and no positive-definite inertia: the mass matrix would be singular",
                    b.joint_name,
                    b.links.join(", "),
                    b.inertia.mass
                ));
            }
        }
        match faults.len() {
            0 => Ok(()),
            1 => Err(self.err(faults.remove(0))),
            n => {
                let more = n.saturating_sub(MAX_CHAIN_FAULTS);
                faults.truncate(MAX_CHAIN_FAULTS);
                let tail = if more > 0 { format!("; and {more} more") } else { String::new() };
                Err(self.err(format!("{n} faults on the arm: {}{tail}", faults.join("; "))))
            }
        }
    }
}

/// How many faults of a chain one error names ([`Chain::new`]).
pub const MAX_CHAIN_FAULTS: usize = 20;

/// Which limit [`Chain::first_violation`] checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitKind {
    /// Joint position (rad or m).
    Position,
    /// Joint velocity (rad/s or m/s).
    Velocity,
    /// Joint torque or force (N·m or N).
    Effort,
}

fn exceeds(x: f64, limit: f64) -> bool {
    limit > 0.0 && x.abs() > limit * (1.0 + 1e-9)
}

/// Unit quaternion of a pose with `w >= 0` (the sign convention of every file postgrasp writes).
#[must_use]
pub fn quaternion_w_positive(pose: &Pose) -> UnitQuaternion<f64> {
    let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
    if q.w < 0.0 {
        UnitQuaternion::new_unchecked(-q.into_inner())
    } else {
        q
    }
}
