//! A rapier3d (f64) world: the arm as a multibody built from the project's
//! validated [`Chain`] (one source of truth for plant and controller model),
//! a fixed table and the object as a dynamic box resting on it by contact.
//!
//! Conventions carried over from the analytic core: gravity (0, 0, −9.81) in the
//! base frame (rapier's default is −Y), dt = 1 ms (default 1/60 s), one solver
//! iteration (default 4), multibody joint damping 0 (rapier's default 0.1).
//! The arm has no colliders: Baxter's primitive shapes overlap at rest, and the
//! fingers are not simulated closing on the object, so arm contacts would be
//! artefacts; the table and the object collide, except while the object is held.
//!
//! How joint torques enter is in [`crate::engine::actuation`].

use nalgebra::Vector3;
use rapier3d_f64::prelude::*;

use crate::engine::convert::{mat_to_glam, pose_from_glam, pose_to_glam, vec_from_glam, vec_to_glam};
use crate::model::{Chain, ObjectSpec, Table};
use crate::spatial::{Pose, SpatialInertia};

/// Settings of the simulated world.
#[derive(Clone, Copy, Debug)]
pub struct WorldOptions {
    /// Time step (s); default 1e-3.
    pub dt: f64,
    /// Solver iterations per step; default 1 (matched the analytic model most tightly).
    pub solver_iterations: usize,
    /// Friction of the object on the table; default 0.8.
    pub friction: f64,
}

impl Default for WorldOptions {
    fn default() -> Self {
        WorldOptions { dt: 1e-3, solver_iterations: 1, friction: 0.8 }
    }
}

/// What the world holds besides the robot: the scene's table and object (the
/// object where it stands at the start), and the fingers of a friction grasp.
#[derive(Clone, Debug)]
pub struct Props {
    /// The table box.
    pub table: Table,
    /// The object: its solid, mass properties and start pose.
    pub object: ObjectSpec,
    /// Fingers that hold the object by friction (`None`: the object is fixed to the hand when grasped).
    pub fingers: Option<crate::engine::FingerSpec>,
}

/// One simulated finger.
#[derive(Clone, Debug)]
pub(crate) struct Finger {
    pub(crate) handle: RigidBodyHandle,
    pub(crate) collider: ColliderHandle,
}

/// Collision groups: pads touch only the object; the table does not see the pads.
pub(crate) const PADS: Group = Group::GROUP_1;
pub(crate) const OBJECT: Group = Group::GROUP_2;
pub(crate) const TABLE: Group = Group::GROUP_3;

/// The rapier world of one simulated run.
pub struct SimWorld {
    /// rapier's bodies, colliders, joints and pipeline.
    pub world: PhysicsWorld,
    pub(crate) base: RigidBodyHandle,
    pub(crate) arm: Vec<RigidBodyHandle>,
    /// Joint axis of each arm body, in its body frame.
    pub(crate) axes: Vec<Vector3<f64>>,
    pub(crate) parents: Vec<Option<usize>>,
    /// Whether each arm joint is prismatic (else revolute).
    pub(crate) prismatic: Vec<bool>,
    /// Each arm body's CoM in its body frame.
    pub(crate) coms: Vec<Vector3<f64>>,
    object: Option<RigidBodyHandle>,
    pub(crate) object_collider: Option<ColliderHandle>,
    /// The simulated fingers (friction grasp), their sliding axes and CoMs in their body frames.
    pub(crate) fingers: Vec<Finger>,
    pub(crate) finger_axes: Vec<Vector>,
    pub(crate) finger_coms: Vec<Vector3<f64>>,
    /// The arm body carrying the fingers.
    pub(crate) finger_parent: Option<usize>,
    held: Option<Held>,
    /// Each arm body's own mass properties, and the object's (body frames).
    own_mprops: Vec<MassProperties>,
    object_mprops: MassProperties,
    pub(crate) nv: usize,
}

/// The object while it is held: its mass is the holding body's (one rigid body,
/// no multibody link of its own), its rapier body is disabled and follows the hand.
#[derive(Clone, Copy, Debug)]
struct Held {
    /// The arm body holding it.
    body: usize,
    /// Its pose in that body's frame.
    body_from_object: Pose,
}

fn mass_properties(i: &SpatialInertia) -> MassProperties {
    MassProperties::with_inertia_matrix(vec_to_glam(&i.com()), i.mass, mat_to_glam(&i.inertia_com()))
}

impl SimWorld {
    /// Build the world with the arm at `q0`.
    #[must_use]
    pub fn new(chain: &Chain, props: Option<&Props>, q0: &[f64], opts: WorldOptions) -> SimWorld {
        let mut world = PhysicsWorld::new();
        world.gravity = vec_to_glam(&chain.gravity);
        world.integration_parameters.dt = opts.dt;
        world.integration_parameters.num_solver_iterations = opts.solver_iterations;
        let base = world.insert_body(RigidBodyBuilder::fixed().build());
        let mut arm = Vec::with_capacity(chain.nv());
        let own_mprops: Vec<MassProperties> = chain.bodies.iter().map(|b| mass_properties(&b.inertia)).collect();
        for (i, b) in chain.bodies.iter().enumerate() {
            let rb = RigidBodyBuilder::dynamic().additional_mass_properties(own_mprops[i]).can_sleep(false).build();
            let h = world.insert_body(rb);
            let parent = b.parent.map_or(base, |p| arm[p]);
            // Revolute joints turn about, prismatic joints slide along, the joint frames'
            // local x: align x with the axis.
            let align = Rotation::from_rotation_arc(Vector::X, vec_to_glam(&b.axis));
            let frame1 = pose_to_glam(&b.parent_from_joint) * rapier3d_f64::math::Pose::from_rotation(align);
            let frame2 = rapier3d_f64::math::Pose::from_rotation(align);
            let mask = if b.is_prismatic() {
                JointAxesMask::LOCKED_PRISMATIC_AXES
            } else {
                JointAxesMask::LOCKED_REVOLUTE_AXES
            };
            let joint = GenericJointBuilder::new(mask).local_frame1(frame1).local_frame2(frame2).build();
            let inserted = world.multibody_joints.insert(parent, h, joint, true);
            debug_assert!(inserted.is_some(), "joint {i} forms a valid tree");
            arm.push(h);
        }
        let mut sim = SimWorld {
            world,
            base,
            arm,
            axes: chain.bodies.iter().map(|b| b.axis).collect(),
            parents: chain.bodies.iter().map(|b| b.parent).collect(),
            prismatic: chain.bodies.iter().map(crate::model::Body::is_prismatic).collect(),
            coms: chain.bodies.iter().map(|b| b.inertia.com()).collect(),
            object: None,
            object_collider: None,
            fingers: Vec::new(),
            finger_axes: Vec::new(),
            finger_coms: Vec::new(),
            finger_parent: None,
            held: None,
            own_mprops,
            object_mprops: MassProperties::default(),
            nv: chain.nv(),
        };
        // Set q0 link by link (the multibody's dof indices exist only after its first step).
        let ids: Vec<usize> =
            sim.arm.iter().filter_map(|h| sim.world.multibody_joints.rigid_body_link(*h).map(|l| l.id)).collect();
        if let Some((mb, _)) = sim.multibody_mut() {
            for (id, &x) in ids.iter().zip(q0) {
                if let Some(link) = mb.link_mut(*id) {
                    link.joint.apply_displacement(&[x]);
                }
            }
        }
        sim.sync_bodies();
        sim.zero_damping();
        if let Some(p) = props {
            // With fingers, the groups keep the pads off the table (they touch only the object).
            let groups = |member: Group| {
                if p.fingers.is_some() {
                    InteractionGroups::new(member, Group::ALL, InteractionTestMode::And)
                } else {
                    InteractionGroups::all()
                }
            };
            let table = ColliderBuilder::cuboid(p.table.size.x / 2.0, p.table.size.y / 2.0, p.table.size.z / 2.0)
                .translation(vec_to_glam(&p.table.position))
                .friction(opts.friction)
                .collision_groups(groups(TABLE))
                .solver_groups(groups(TABLE))
                .build();
            sim.world.colliders.insert(table);
            sim.object_mprops = MassProperties::with_inertia_matrix(
                vec_to_glam(&p.object.com),
                p.object.mass,
                mat_to_glam(&p.object.inertia_com),
            );
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose_to_glam(&p.object.base_from_object))
                .additional_mass_properties(sim.object_mprops)
                .can_sleep(false)
                .build();
            let h = sim.world.bodies.insert(rb);
            // The pads combine by Min: raising the object's coefficient to theirs makes the
            // pad-object friction exactly the pads'.
            let friction = p.fingers.as_ref().map_or(opts.friction, |f| opts.friction.max(f.friction));
            let c = crate::engine::solid::collider(&p.object.solid)
                .density(0.0)
                .friction(friction)
                .collision_groups(groups(OBJECT))
                .solver_groups(groups(OBJECT))
                .build();
            sim.object_collider = Some(sim.world.colliders.insert_with_parent(c, h, &mut sim.world.bodies));
            sim.object = Some(h);
            if let Some(f) = &p.fingers {
                sim.finger_parent = Some(f.body);
                sim.add_fingers(f);
            }
        }
        sim
    }

    pub(crate) fn multibody_mut(&mut self) -> Option<(&mut rapier3d_f64::dynamics::Multibody, usize)> {
        self.world.multibody_joints.get_mut(MultibodyJointHandle(self.arm[0].0))
    }

    pub(crate) fn multibody(&self) -> Option<(&rapier3d_f64::dynamics::Multibody, usize)> {
        self.world.multibody_joints.get(MultibodyJointHandle(self.arm[0].0))
    }

    /// rapier gives every multibody dof a damping of 0.1; the model has none.
    pub(crate) fn zero_damping(&mut self) {
        if let Some((mb, _)) = self.multibody_mut() {
            mb.damping_mut().fill(0.0);
        }
    }

    pub(crate) fn sync_bodies(&mut self) {
        let bodies = &mut self.world.bodies;
        if let Some((mb, _)) = self.world.multibody_joints.get_mut(MultibodyJointHandle(self.arm[0].0)) {
            mb.forward_kinematics(bodies, true);
            mb.update_rigid_bodies(bodies, true);
        }
    }

    /// The arm's joint-space mass matrix at the current configuration as
    /// rapier's multibody assembles it from its links' own mass properties (the
    /// fingers' links included, their joints held), in the chain's joint order:
    /// `M` without the step's damping, springs and Coriolis terms. `None`
    /// without a multibody, when a joint is not one of its degrees of freedom,
    /// or before the first step (rapier gives the links their world mass
    /// properties there: until then the matrix is singular).
    pub fn mass_matrix(&mut self) -> Option<nalgebra::DMatrix<f64>> {
        let links = &self.world.multibody_joints;
        let ids: Option<Vec<usize>> = self.arm.iter().map(|h| links.rigid_body_link(*h).map(|l| l.id)).collect();
        let ids = ids?;
        // The bodies' poses and world-frame mass properties at the current coordinates.
        self.sync_bodies();
        let bodies = &self.world.bodies;
        let (mb, _) = self.world.multibody_joints.get_mut(MultibodyJointHandle(self.arm[0].0))?;
        // Reassembles M at dt = 0 (no damping, spring or Coriolis terms) and factorises it.
        mb.dof_inverse_inertia(bodies);
        let n = mb.ndofs();
        let lu = mb.inv_augmented_mass();
        let mut m_inv = nalgebra::DMatrix::<f64>::identity(n, n);
        if lu.l().nrows() != n || !lu.solve_mut(&mut m_inv) {
            return None;
        }
        let m = m_inv.try_inverse()?;
        let dofs: Option<Vec<usize>> = ids.iter().map(|&id| mb.link(id).map(|l| l.assembly_id())).collect();
        let dofs = dofs?;
        Some(nalgebra::DMatrix::from_fn(dofs.len(), dofs.len(), |i, j| m[(dofs[i], dofs[j])]))
    }

    /// Joint positions and velocities of the arm.
    #[must_use]
    pub fn state(&self) -> (Vec<f64>, Vec<f64>) {
        let mut q = vec![0.0; self.nv];
        let mut v = vec![0.0; self.nv];
        if let Some((mb, _)) = self.multibody() {
            let gv = mb.generalized_velocity();
            for (i, h) in self.arm.iter().enumerate() {
                if let Some(id) = self.world.multibody_joints.rigid_body_link(*h) {
                    if let Some(link) = mb.link(id.id) {
                        // Coordinates are [linear x, y, z; angular x, y, z] of the joint frame.
                        q[i] = link.joint().coords()[if self.prismatic[i] { 0 } else { 3 }];
                        v[i] = gv[link.assembly_id()];
                    }
                }
            }
        }
        (q, v)
    }

    /// Advance by one time step.
    pub fn step(&mut self) {
        self.world.step();
        // rapier rebuilds the damping vector whenever the multibody's topology changes (its first step).
        self.zero_damping();
    }

    /// Pose of the object in the base frame.
    #[must_use]
    pub fn object_pose(&self) -> Option<Pose> {
        if let Some(held) = &self.held {
            return self.body_pose(held.body).map(|p| p * held.body_from_object);
        }
        self.object.and_then(|h| self.world.bodies.get(h)).map(|rb| pose_from_glam(rb.position()))
    }

    /// Velocity of the object's CoM and its angular velocity, base frame (m/s, rad/s):
    /// while held, the hand's at that point.
    #[must_use]
    pub fn object_velocity(&self) -> Option<(Vector3<f64>, Vector3<f64>)> {
        if let Some(held) = &self.held {
            let com = self.object_pose()? * nalgebra::Point3::from(vec_from_glam(self.object_mprops.local_com));
            return self.velocity_at(held.body, &com.coords);
        }
        let rb = self.world.bodies.get(self.object?)?;
        Some((vec_from_glam(rb.linvel()), vec_from_glam(rb.angvel())))
    }

    /// Velocity of the point `p` (base frame) fixed to arm body `body`, and the
    /// body's angular velocity, from the joint velocities and the bodies' poses now:
    /// `ω = Σ zⱼ vⱼ`, `ṗ = Σ zⱼ × (p − oⱼ) vⱼ` (`zⱼ vⱼ` for a prismatic joint) over
    /// the joints from the base to `body`. (rapier's own link velocities are those
    /// of the configuration before the step's position update: O(dt) off.)
    fn velocity_at(&self, body: usize, p: &Vector3<f64>) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let (_, v) = self.state();
        let (mut lin, mut ang) = (Vector3::zeros(), Vector3::zeros());
        let mut j = Some(body);
        while let Some(i) = j {
            let pose = self.body_pose(i)?;
            let z = pose.rotation * self.axes[i];
            if self.prismatic[i] {
                lin += z * v[i];
            } else {
                lin += z.cross(&(p - pose.translation.vector)) * v[i];
                ang += z * v[i];
            }
            j = self.parents[i];
        }
        Some((lin, ang))
    }

    /// Pose of arm body `i` in the base frame.
    #[must_use]
    pub fn body_pose(&self, i: usize) -> Option<Pose> {
        self.world.bodies.get(self.arm[i]).map(|rb| pose_from_glam(rb.position()))
    }

    /// Fix the object to arm body `body` where it is now. While held, the object's
    /// mass properties are added to that body's (a rigid attachment is one rigid
    /// body: this spares the multibody a link, whose mass-matrix and kinematics
    /// terms are most of a step's cost), and its own body is disabled, so it has no
    /// contacts (the held object's contact with the table is in no model: the plan
    /// sets it down where it was picked up, up to the contact solver's penetration).
    /// Returns the object pose in that body's frame.
    pub fn attach_object(&mut self, body: usize) -> Option<Pose> {
        if self.held.is_some() {
            return None;
        }
        let obj = self.object?;
        let body_pose = self.body_pose(body)?;
        let obj_pose = self.object_pose()?;
        let body_from_object = body_pose.inverse() * obj_pose;
        let joined = self.own_mprops[body] + self.object_mprops.transform_by(&pose_to_glam(&body_from_object));
        self.world.bodies.get_mut(self.arm[body])?.set_additional_mass_properties(joined, true);
        self.coms[body] = vec_from_glam(joined.local_com);
        if let Some(o) = self.world.bodies.get_mut(obj) {
            o.set_enabled(false);
        }
        self.held = Some(Held { body, body_from_object });
        Some(body_from_object)
    }

    /// Release the object: it becomes a free body again where the hand holds it,
    /// moving with the hand's velocity at that point, and the holding body gets
    /// its own mass back.
    pub fn release_object(&mut self) {
        let Some(held) = self.held else { return };
        let pose = self.object_pose().map(|p| pose_to_glam(&p));
        let (linvel, angvel) = self.object_velocity().unwrap_or_default();
        self.held = None;
        let own = self.own_mprops[held.body];
        self.coms[held.body] = vec_from_glam(own.local_com);
        if let Some(rb) = self.world.bodies.get_mut(self.arm[held.body]) {
            rb.set_additional_mass_properties(own, true);
        }
        if let (Some(obj), Some(pose)) = (self.object.and_then(|h| self.world.bodies.get_mut(h)), pose) {
            obj.set_position(pose, true);
            obj.set_linvel(vec_to_glam(&linvel), true);
            obj.set_angvel(vec_to_glam(&angvel), true);
            obj.set_enabled(true);
        }
    }

    #[must_use]
    /// Whether the object is held.
    pub fn attached(&self) -> bool {
        self.held.is_some()
    }
}
