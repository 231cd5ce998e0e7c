//! Two fingers that hold the object by friction: prismatic links of the arm's
//! multibody on the tool frame's body, sliding along tool ±y, each carrying a
//! box pad that touches only the object.
//!
//! Finger `+y` (index 0) slides along tool +y, finger `−y` (index 1) along tool
//! −y; each finger's coordinate is its pad face's distance from the tool's y = 0
//! plane (half the opening when centred). A finger's body frame is the tool
//! frame shifted by that distance, so its pad box sits at `(0, ±t/2, z_c)`.
//!
//! Contact settings (rapier's defaults where not named): the pads and the object
//! are resolved with per-point Coulomb friction cones (`FrictionModel::Coulomb`;
//! multibody links use it whatever the setting, and the object, a rigid body,
//! would otherwise get the simplified twist model); the pad-object friction is
//! exactly the pads' coefficient (`CoefficientCombineRule::Min` on the pads, the
//! object's own coefficient raised to at least it); contacts are neither
//! recycled nor clustered, so every step's manifolds and impulses are fresh; the
//! contact spring's natural frequency, the solver iterations and the Gauss-Seidel
//! sweeps in each are the
//! [`FingerSpec`]'s.

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::prelude::*;
use rapier3d_f64::utils::OrthonormalBasis;

use crate::engine::convert::{mat_to_glam, pose_to_glam, vec_from_glam, vec_to_glam};
use crate::engine::world::{Finger, SimWorld, OBJECT, PADS};
use crate::spatial::Pose;

/// The simulated fingers of a friction grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct FingerSpec {
    /// The arm body carrying them (the tool frame's body).
    pub body: usize,
    /// The tool frame in that body's frame.
    pub body_from_tool: Pose,
    /// Mass of one finger (kg).
    pub mass: f64,
    /// Its rotational inertia about its CoM, tool axes (kg·m²).
    pub inertia_com: Matrix3<f64>,
    /// Half extents of a pad box (tool axes, m).
    pub pad_half: Vector3<f64>,
    /// Tool z of the pad box's centre (m).
    pub pad_z: f64,
    /// Each finger's coordinate at the start (m).
    pub open: f64,
    /// Pad-object friction coefficient.
    pub friction: f64,
    /// Natural frequency of the contact spring (Hz; rapier's default 30).
    pub contact_frequency: f64,
    /// Solver iterations per step.
    pub solver_iterations: usize,
    /// Gauss-Seidel sweeps inside each solver iteration (rapier's default 1).
    pub pgs_iterations: usize,
}

/// What one pad does to the object at a step (base frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PadForce {
    /// The normal force's magnitude (N).
    pub normal: f64,
    /// The tangential (friction) force on the object (N).
    pub tangential: Vector3<f64>,
    /// The contact normal pointing into the object.
    pub direction: Vector3<f64>,
    /// The contact points' centre, weighted by their normal impulses (m).
    pub point: Vector3<f64>,
    /// Contact points with a positive normal impulse.
    pub points: usize,
}

impl PadForce {
    /// The pad's whole force on the object (N).
    #[must_use]
    pub fn force(&self) -> Vector3<f64> {
        self.direction * self.normal + self.tangential
    }
}

impl SimWorld {
    /// Add the two fingers to the arm's multibody, open at `spec.open`.
    pub(crate) fn add_fingers(&mut self, spec: &FingerSpec) {
        let p = &mut self.world.integration_parameters;
        p.friction_model = FrictionModel::Coulomb;
        p.contact_recycling = false;
        p.contact_clustering = false;
        p.num_solver_iterations = spec.solver_iterations;
        p.num_internal_pgs_iterations = spec.pgs_iterations;
        p.contact_softness.natural_frequency = spec.contact_frequency;
        let parent = self.arm[spec.body];
        for sign in [1.0, -1.0] {
            let com = Vector3::new(0.0, sign * spec.pad_half.y, spec.pad_z);
            let rb = RigidBodyBuilder::dynamic()
                .additional_mass_properties(MassProperties::with_inertia_matrix(
                    vec_to_glam(&com),
                    spec.mass,
                    mat_to_glam(&spec.inertia_com),
                ))
                .can_sleep(false)
                .build();
            let h = self.world.insert_body(rb);
            let axis = Vector::new(0.0, sign, 0.0);
            let align = Rotation::from_rotation_arc(Vector::X, axis);
            let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
                .local_frame1(pose_to_glam(&spec.body_from_tool) * rapier3d_f64::math::Pose::from_rotation(align))
                .local_frame2(rapier3d_f64::math::Pose::from_rotation(align))
                .build();
            self.world.multibody_joints.insert(parent, h, joint, true);
            let c = ColliderBuilder::cuboid(spec.pad_half.x, spec.pad_half.y, spec.pad_half.z)
                .translation(vec_to_glam(&com))
                .density(0.0)
                .friction(spec.friction)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(InteractionGroups::new(PADS, Group::NONE, InteractionTestMode::And))
                .solver_groups(InteractionGroups::new(PADS, OBJECT, InteractionTestMode::And))
                .build();
            let collider = self.world.colliders.insert_with_parent(c, h, &mut self.world.bodies);
            self.fingers.push(Finger { handle: h, collider });
            self.finger_axes.push(axis);
            self.finger_coms.push(com);
        }
        self.for_each_finger_joint(|joint| joint.apply_displacement(&[spec.open]));
        self.sync_bodies();
        self.zero_damping();
    }

    /// Let the pads touch the object (`true`) or pass through it: they are
    /// added passing through it, for the approach, a joint-space move that no
    /// check keeps clear of the object (the study begins at the pre-grasp).
    pub fn pads_touch(&mut self, on: bool) {
        let filter = if on { OBJECT } else { Group::NONE };
        for f in &self.fingers {
            if let Some(c) = self.world.colliders.get_mut(f.collider) {
                c.set_collision_groups(InteractionGroups::new(PADS, filter, InteractionTestMode::And));
            }
        }
    }

    /// Each finger's coordinate (m) and its rate (m/s): `[(d₊, ḋ₊), (d₋, ḋ₋)]`.
    #[must_use]
    pub fn finger_state(&self) -> Option<[(f64, f64); 2]> {
        let (mb, _) = self.multibody()?;
        let gv = mb.generalized_velocity();
        let mut out = [(0.0, 0.0); 2];
        for (o, f) in out.iter_mut().zip(&self.fingers) {
            let id = self.world.multibody_joints.rigid_body_link(f.handle)?;
            let link = mb.link(id.id)?;
            *o = (link.joint().coords()[0], gv[link.assembly_id()]);
        }
        (self.fingers.len() == 2).then_some(out)
    }

    /// Drive both fingers with rapier's joint motor (force-based, solved implicitly
    /// with the contacts, so stiff gains stay stable at any finger mass): towards
    /// coordinate `target` (m) with `stiffness` (N/m), at velocity `velocity`
    /// (m/s) with `damping` (N·s/m), never harder than `max_force` (N).
    pub fn drive_fingers(&mut self, target: f64, velocity: f64, stiffness: f64, damping: f64, max_force: f64) {
        self.for_each_finger_joint(|joint| {
            let data = &mut joint.data;
            data.set_motor_model(JointAxis::LinX, MotorModel::ForceBased);
            data.set_motor(JointAxis::LinX, target, velocity, stiffness, damping);
            data.set_motor_max_force(JointAxis::LinX, max_force);
        });
    }

    /// Apply `f` to each finger's multibody joint.
    fn for_each_finger_joint(&mut self, mut f: impl FnMut(&mut MultibodyJoint)) {
        let ids: Vec<usize> = self
            .fingers
            .iter()
            .filter_map(|f| self.world.multibody_joints.rigid_body_link(f.handle).map(|l| l.id))
            .collect();
        if let Some((mb, _)) = self.multibody_mut() {
            for id in ids {
                if let Some(link) = mb.link_mut(id) {
                    f(&mut link.joint);
                }
            }
        }
    }

    /// Push each finger along its own sliding axis with `force` (N; negative closes),
    /// the reaction on the hand; adds to the torques of [`SimWorld::set_torques`].
    pub fn add_finger_forces(&mut self, force: [f64; 2]) {
        let Some(&body) = self.finger_parent.as_ref() else { return };
        for (k, f) in force.iter().enumerate() {
            let Some(finger) = self.fingers.get(k) else { continue };
            let (h, com, axis) = (finger.handle, vec_to_glam(&self.finger_coms[k]), self.finger_axes[k]);
            self.push_joint_force(h, com, Some(body), vec_from_glam(axis), *f, true);
        }
    }

    /// What each pad does to the object now (from the last step's contact impulses).
    #[must_use]
    pub fn pad_forces(&self) -> [PadForce; 2] {
        let dt = self.world.integration_parameters.dt;
        let mut out = [PadForce {
            normal: 0.0,
            tangential: Vector3::zeros(),
            direction: Vector3::zeros(),
            point: Vector3::zeros(),
            points: 0,
        }; 2];
        let Some(obj) = self.object_collider else { return out };
        for (o, finger) in out.iter_mut().zip(&self.fingers) {
            let Some(pair) = self.world.contact_pair(finger.collider, obj) else { continue };
            // The solver pushes collider 1's body along −n (n from collider 1 to 2):
            // on the object, ±(λ_n·(−n) + friction), + when the object is collider 1.
            let object_first = pair.collider1 == obj;
            let sign = if object_first { 1.0 } else { -1.0 };
            let (mut total, mut moment_point, mut weight) = (Vector3::zeros(), Vector3::zeros(), 0.0);
            for m in pair.solver_manifolds() {
                let dir1 = -m.data.normal;
                let t1 = dir1.orthonormal_vector();
                let t2 = dir1.cross(t1);
                for sc in &m.data.solver_contacts {
                    let id = (sc.contact_id[0] & !rapier3d_f64::geometry::NEW_CONTACT_BIT) as usize;
                    let Some(c) = m.points.get(id) else { continue };
                    let d = &c.data;
                    let f = (dir1 * d.impulse + t1 * d.tangent_impulse.x + t2 * d.tangent_impulse.y) * (sign / dt);
                    total += vec_from_glam(f);
                    if d.impulse > 0.0 {
                        let (p1, p2) = m.data.solver_contact_world_points(sc, &self.world.bodies);
                        moment_point += vec_from_glam((p1 + p2) * 0.5) * d.impulse;
                        weight += d.impulse;
                        o.points += 1;
                    }
                    o.direction = vec_from_glam(dir1 * sign);
                }
            }
            o.normal = total.dot(&o.direction);
            o.tangential = total - o.direction * o.normal;
            if weight > 0.0 {
                o.point = moment_point / weight;
            }
        }
        out
    }
}
