//! The friction grasp in the simulation: the fingers' control through the
//! phases, the controller's model of arm + fingers (+ object), and the slip of
//! the object in the hand.
//!
//! **Fingers.** Each finger is a prismatic link on the tool frame's body
//! ([`crate::engine::fingers`]). Its mass and rotational inertia are those of
//! the URDF links named by `[gripper] finger_links` (each with the links below
//! it), taken out of the arm's lumped wrist body; without `finger_links`, a box
//! of `[gripper] finger_mass` the size of the scene's finger. In both cases the
//! finger's CoM is placed at its pad box's centre: a scene's fingers (their size
//! and opening) need not be the URDF's.
//!
//! **Control**, per finger along its own closing coordinate `d` (opening = d₊ + d₋),
//! by rapier's joint motor (force-based, solved implicitly with the contacts: an
//! explicit PD on a 30 g finger at dt = 1 ms is unstable beyond c = 2m/dt = 60 N·s/m):
//! - open (approach, descent) and release: `f = clamp(k (d_open − d) − c ḋ, ±F)`,
//!   `d_open` half the grasp's width plus [`PRESHAPE_CLEARANCE`] (a hand
//!   pre-shaped to the object), at most half the stroke `max_opening`;
//! - close (the grasp hold and the task): `f = clamp(−c (ḋ + v_close), ±F)` with
//!   `c v_close ≫ F`: the finger closes at `v_close` until the pad meets the
//!   object, where the clamp makes the squeeze exactly `F`;
//! - both fingers also get a weak, explicit centring force on their midpoint
//!   `m = (d₊ − d₋)/2`, `f_c = −k_c m − c_c ṁ` along tool +y (balanced free
//!   fingers otherwise drift together along the closing axis).
//!
//! **Model.** The computed-torque controller's model is the arm without the
//! simulated fingers, plus both fingers as payloads where they are (updated at
//! the task's start and at the release), plus the object where it is in the
//! hand at the task's start, until the release.
//!
//! **Slip.** From the task's start to the release, the object's pose in the tool
//! frame against the one at the task's start, from the bodies' poses (not
//! contact data): the displacement (mm) of the object's point that was at the
//! pads' contact centre (so an object pivoting between the pads shows as
//! rotation, not as the swing of its far end), and the rotation angle (deg).

use nalgebra::{Matrix3, Vector3};

use crate::engine::{FingerSpec, PadForce, SimWorld};
use crate::error::Error;
use crate::model::{Chain, Payload};
use crate::pipeline::Setup;
use crate::planning::Grasp;
use crate::spatial::{Pose, SpatialInertia};

/// Settings of the friction grasp's simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionSettings {
    /// Natural frequency of the contact spring (Hz); default 300. At rapier's
    /// default 30 Hz the pads sank 5.5 mm into the object at 20 N (0.27 mm/N) and
    /// it crept 0.6 mm in the hand; at 300 Hz 0.05 mm and 0.1 mm.
    pub contact_frequency: f64,
    /// Solver iterations per step with fingers; default 2 (1 lets the held object creep:
    /// 0.037 N·m RMS torque difference on s1 over the paper's held runs, against 0.020 at 2 and
    /// 0.018 at 4; 4 costs 1.8 times 2).
    pub solver_iterations: usize,
    /// Gauss-Seidel sweeps inside each solver iteration with fingers; default 4
    /// (rapier's default is 1). One sweep cannot balance the two pads against a
    /// light wrist: on the xArm7 as published (last link 0.17 kg, fingers 0.05 kg,
    /// 0.8 kg box, 30 N, μ = 0.5) the fingers and the box drifted together along
    /// the closing axis at ~24 mm/s whatever the centring spring (200 to 20 000 N/m)
    /// and every run dropped, margins up to 3.73; 2 sweeps give 12 of 12
    /// comparable runs agreeing, 4 sweeps 12 of 12, with Baxter's unchanged.
    pub pgs_iterations: usize,
    /// Closing speed of each finger before contact (m/s); default 0.05.
    pub close_speed: f64,
    /// Slip beyond which a run is `slipped`: translation (mm); default 2. Held
    /// runs stay below 0.42 mm on every shipped object (the bottle's), the box
    /// below 0.1 mm; at 5 mm (the default before 2026-12-18) a mug that slid 4 mm
    /// down the pads until their top edge met its rim counted as held.
    pub slip_mm: f64,
    /// ... or rotation (deg); default 3.
    pub slip_deg: f64,
    /// The object is `dropped` when it moves this far in the hand (mm); default 50.
    pub drop_mm: f64,
    /// ... or a pad touches it not at all for this many steps in a row; default 20.
    pub lost_steps: usize,
}

impl Default for FrictionSettings {
    fn default() -> Self {
        FrictionSettings {
            contact_frequency: 300.0,
            solver_iterations: 2,
            pgs_iterations: 4,
            close_speed: 0.05,
            slip_mm: 2.0,
            slip_deg: 3.0,
            drop_mm: 50.0,
            lost_steps: 20,
        }
    }
}

/// The friction grasp at one control step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GripStep {
    /// Each finger's closing coordinate (m): `[+y, −y]`.
    pub fingers: [f64; 2],
    /// What each pad does to the object.
    pub pads: [PadForce; 2],
    /// The object's translation in the hand since the task's start (mm).
    pub slip_mm: f64,
    /// Its rotation in the hand since the task's start (deg).
    pub slip_deg: f64,
}

/// Which way the fingers are driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FingerMode {
    /// Held open.
    Open,
    /// Closing, then squeezing with the force.
    Squeeze,
}

/// The friction grasp of one run.
pub(crate) struct FrictionGrip {
    pub(crate) settings: FrictionSettings,
    pub(crate) spec: FingerSpec,
    /// The arm without the simulated fingers.
    pub(crate) arm: Chain,
    /// The squeeze force (N).
    pub(crate) force: f64,
    /// The object in the tool frame at the task's start.
    pub(crate) tool_from_object0: Option<Pose>,
    /// Where slip is measured: the pads' contact centre, tool frame.
    pub(crate) slip_point: Vector3<f64>,
    pub(crate) mode: FingerMode,
    pub(crate) lost: usize,
    pub(crate) max_slip: (f64, f64),
    /// When slip first went beyond the thresholds (s).
    pub(crate) slipped_at: Option<f64>,
    /// When the object was lost (s).
    pub(crate) dropped_at: Option<f64>,
}

impl FrictionGrip {
    /// The fingers of `setup`'s gripper and the arm without them; errors name a
    /// `finger_links` entry that is not a link carried by the tool's body.
    pub(crate) fn new(setup: &Setup, grasp: &Grasp, settings: FrictionSettings) -> Result<FrictionGrip, Error> {
        let g = &setup.scene.gripper;
        let chain = &setup.chain;
        let frame = &chain.frames[setup.frame];
        let body = setup.tool_body;
        let tool_rot = frame.body_from_frame.rotation;
        let (arm, mass, inertia_com) = match &g.finger_links {
            Some(links) => {
                let mut arm = chain.clone();
                let mut parts = Vec::new();
                for l in links {
                    let (a, b, removed) = arm.without_subtree(&setup.tree, l)?;
                    if b != body {
                        return Err(crate::planning::field_err(
                            &setup.scene.source,
                            "gripper.finger_links",
                            format!(
                                "'{l}' is not carried by the tool frame's body '{}'",
                                chain.bodies[body].joint_name
                            ),
                        ));
                    }
                    arm = a;
                    parts.push(removed);
                }
                // The two fingers' mean mass and inertia about their own CoMs, in tool axes.
                let m = parts.iter().map(|p| p.mass).sum::<f64>() / parts.len() as f64;
                let i = parts.iter().map(|p| p.inertia_com()).sum::<Matrix3<f64>>() / parts.len() as f64;
                (arm, m, tool_rot.matrix().transpose() * i * tool_rot.matrix())
            }
            None => (
                chain.clone(),
                g.finger_mass,
                SpatialInertia::uniform_box(g.finger_mass, Vector3::from(g.finger)).inertia_com(),
            ),
        };
        let (pad, pad_z) = g.pad_box();
        let patch = setup.pad_patch(grasp);
        // The hand pre-shaped to the grasp's width plus PRESHAPE_CLEARANCE per side, within its stroke.
        let open = match patch {
            Some(p) if p.width / 2.0 + PRESHAPE_CLEARANCE < g.max_opening / 2.0 - 1e-9 => {
                p.width / 2.0 + PRESHAPE_CLEARANCE
            }
            _ => g.max_opening / 2.0,
        };
        let spec = FingerSpec {
            body,
            body_from_tool: frame.body_from_frame,
            mass,
            inertia_com,
            pad_half: pad / 2.0,
            pad_z,
            open,
            friction: g.friction.unwrap_or(0.0),
            contact_frequency: settings.contact_frequency,
            solver_iterations: settings.solver_iterations,
            pgs_iterations: settings.pgs_iterations,
        };
        Ok(FrictionGrip {
            settings,
            spec,
            arm,
            force: g.force.unwrap_or(0.0),
            tool_from_object0: None,
            slip_point: patch.map_or(Vector3::zeros(), |p| p.centre),
            mode: FingerMode::Open,
            lost: 0,
            max_slip: (0.0, 0.0),
            slipped_at: None,
            dropped_at: None,
        })
    }

    /// The controller's model: the arm, the fingers at `fingers`, and the object at
    /// `tool_from_object` when held.
    pub(crate) fn model(
        &self,
        setup: &Setup,
        fingers: [f64; 2],
        tool_from_object: Option<&Pose>,
    ) -> Result<Chain, Error> {
        let tool = &setup.tool_name;
        let mut m = self.arm.clone();
        for (d, s) in fingers.iter().zip([1.0, -1.0]) {
            let com = Vector3::new(0.0, s * (d + self.spec.pad_half.y), self.spec.pad_z);
            m = m.with_payload(&Payload {
                frame: tool.clone(),
                frame_from_com: Pose::from_parts(com.into(), nalgebra::Rotation3::identity()),
                mass: self.spec.mass,
                inertia_com: self.spec.inertia_com,
            })?;
        }
        match tool_from_object {
            Some(p) => m.with_payload(&setup.payload(*p)),
            None => Ok(m),
        }
    }

    /// The centring force on the fingers' midpoint, per finger along its own coordinate.
    pub(crate) fn centring(state: [(f64, f64); 2]) -> [f64; 2] {
        let mid = (state[0].0 - state[1].0) / 2.0;
        let mid_rate = (state[0].1 - state[1].1) / 2.0;
        let f = -CENTRING_STIFFNESS * mid - CENTRING_DAMPING * mid_rate;
        [f, -f]
    }

    /// Track slip and contact after a task step at time `t`.
    pub(crate) fn track(&mut self, t: f64, tool_from_object: &Pose, pads: &[PadForce; 2]) -> (f64, f64) {
        let Some(x0) = self.tool_from_object0 else { return (0.0, 0.0) };
        let d = x0.inverse() * tool_from_object;
        let p = nalgebra::Point3::from(self.slip_point);
        let mm = ((tool_from_object * (x0.inverse() * p)) - p).norm() * 1e3;
        let deg = d.rotation.angle().to_degrees();
        self.max_slip = (self.max_slip.0.max(mm), self.max_slip.1.max(deg));
        if self.slipped_at.is_none() && (mm > self.settings.slip_mm || deg > self.settings.slip_deg) {
            self.slipped_at = Some(t);
        }
        self.lost = if pads.iter().any(|p| p.points == 0) { self.lost + 1 } else { 0 };
        if self.dropped_at.is_none() && (mm > self.settings.drop_mm || self.lost >= self.settings.lost_steps) {
            self.dropped_at = Some(t);
        }
        (mm, deg)
    }

    /// Drive the fingers for this step (after the arm's torques): the motor as
    /// the mode asks, the centring force explicitly. Returns the coordinates.
    pub(crate) fn actuate(&self, sim: &mut SimWorld) -> [f64; 2] {
        let state = sim.finger_state().unwrap_or([(self.spec.open, 0.0); 2]);
        let f_max = self.force.max(1.0);
        match self.mode {
            FingerMode::Open => sim.drive_fingers(self.spec.open, 0.0, OPEN_STIFFNESS, OPEN_DAMPING, f_max),
            FingerMode::Squeeze => sim.drive_fingers(0.0, -self.settings.close_speed, 0.0, SQUEEZE_DAMPING, self.force),
        }
        let c = Self::centring(state);
        sim.add_finger_forces(c);
        [state[0].0, state[1].0]
    }
}

/// How far each pad stands off the object while the hand is open (m): the
/// fingers open to the grasp's width plus this per side (at most the stroke),
/// so that at the closing speed (0.05 m/s) they meet the object 0.25 s into
/// the grasp hold (0.3 s in the shipped scenes), whatever the object's width.
/// The shipped boxes' widths leave less than this in the stroke: their hands
/// open fully, as before.
pub const PRESHAPE_CLEARANCE: f64 = 0.0125;

/// The open fingers' position motor (N/m, N·s/m).
const OPEN_STIFFNESS: f64 = 2000.0;
const OPEN_DAMPING: f64 = 100.0;
/// The closing fingers' velocity motor (N·s/m): at 0.05 m/s it asks for 500 N,
/// so a blocked finger's motor is at its limit, the squeeze force.
const SQUEEZE_DAMPING: f64 = 1e4;
/// The centring of the fingers' midpoint (N/m, N·s/m): 1 N at 5 mm.
const CENTRING_STIFFNESS: f64 = 200.0;
const CENTRING_DAMPING: f64 = 0.5;

/// A grip margin at or above this predicts that the friction grasp holds.
pub const PREDICTS_HOLD: f64 = 1.2;
/// A grip margin below this predicts that it slips; between the two the model's
/// approximations (the contact's corners, the solver's softness) decide, so
/// runs there are not compared.
pub const PREDICTS_SLIP: f64 = 0.8;

/// The grip margin's prediction against the friction simulation over the
/// comparable runs: friction grasps whose margin is outside
/// `PREDICTS_SLIP`..`PREDICTS_HOLD` and whose simulation held (`ok`,
/// `misplaced`) or lost the object (`slipped`, `dropped`) without saturating.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GripAgreement {
    /// Runs compared.
    pub comparable: usize,
    /// Of them, where the prediction and the simulation agree.
    pub agree: usize,
    /// Each disagreement: the grip margin and the simulated run.
    pub disagreements: Vec<(f64, crate::sim::SimSummary)>,
}

impl GripAgreement {
    /// Whether the run `s` of grip margin `margin` is comparable and, if so,
    /// whether its simulation agrees with the prediction: `None` when the
    /// margin predicts nothing (`PREDICTS_SLIP`..`PREDICTS_HOLD`) or the run
    /// saturated, diverged or never ran.
    #[must_use]
    pub fn verdict(margin: f64, s: &crate::sim::SimSummary) -> Option<bool> {
        use crate::sim::SimStatus;
        let held = match s.status {
            _ if s.saturation_steps > 0 => return None,
            SimStatus::Ok | SimStatus::Misplaced { .. } => true,
            SimStatus::Slipped { .. } | SimStatus::Dropped { .. } => false,
            _ => return None,
        };
        let predicted = if margin >= PREDICTS_HOLD {
            true
        } else if margin < PREDICTS_SLIP {
            false
        } else {
            return None;
        };
        Some(held == predicted)
    }

    /// Compare `(grip margin, simulated run)` pairs; `None` when no run is a friction grasp with a margin.
    pub fn of<'a>(runs: impl IntoIterator<Item = (Option<f64>, &'a crate::sim::SimSummary)>) -> Option<Self> {
        use crate::planning::GraspModel;
        let mut out = GripAgreement::default();
        let mut any = false;
        for (margin, s) in runs {
            let Some(margin) = margin.filter(|_| s.grasp_model == GraspModel::Friction) else { continue };
            any = true;
            let Some(agrees) = Self::verdict(margin, s) else { continue };
            out.comparable += 1;
            if agrees {
                out.agree += 1;
            } else {
                out.disagreements.push((margin, s.clone()));
            }
        }
        any.then_some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The centring force is the spring and damper on the fingers' midpoint
    /// `m = (d₊ − d₋)/2` the module's doc gives: 1 N at 5 mm (200 N/m), none
    /// when the fingers are balanced, equal and opposite on the two fingers'
    /// own coordinates, and the damper on `ṁ` alone.
    #[test]
    fn the_centring_force_is_the_midpoint_spring_and_damper() {
        // Balanced, whatever the opening and the closing speed.
        for (d, v) in [(0.02, -0.05), (0.04, 0.0), (0.0, 0.1)] {
            assert_eq!(FrictionGrip::centring([(d, v), (d, v)]), [0.0, 0.0]);
        }
        // Midpoint 5 mm towards +y (d₊ 25 mm, d₋ 15 mm), at rest: 1 N back.
        let [f, g] = FrictionGrip::centring([(0.025, 0.0), (0.015, 0.0)]);
        assert!((f + 1.0).abs() < 1e-12 && (g - 1.0).abs() < 1e-12, "{f} {g}");
        // Midpoint moving at 0.1 m/s (the fingers at ±0.1 m/s), centred: the damper's 0.5 N·s/m.
        let [f, g] = FrictionGrip::centring([(0.02, 0.1), (0.02, -0.1)]);
        assert!((f + 0.05).abs() < 1e-12 && (g - 0.05).abs() < 1e-12, "{f} {g}");
    }

    /// The controller's model of arm + fingers is the simulated plant: its CRBA
    /// mass matrix equals the one rapier's multibody assembles from the arm's
    /// and the finger bodies' own mass properties (measured 2.5e-15 of the
    /// largest entry), on the shipped friction scene's Baxter with the fingers
    /// from its URDF's links and with box fingers of `finger_mass`, at the start
    /// posture and away from it, the hand open. The fingers' masses sit
    /// symmetric about the tool axis, so a finger placed wrong (its CoM at
    /// `d - w/2` instead of `d + w/2` from the tool axis: 6e-5) moves no CoM and
    /// no gravity torque: only this inertia shows it.
    #[test]
    fn the_controllers_model_has_the_simulated_mass_matrix() {
        use crate::dynamics::crba;
        use crate::engine::WorldOptions;
        use crate::model::Data;
        use crate::planning::Scene;
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
        let text = std::fs::read_to_string(dir.join("paper_friction.toml")).unwrap();
        let boxes: String = text.lines().filter(|l| !l.starts_with("finger_links")).map(|l| format!("{l}\n")).collect();
        for (what, text) in [("URDF fingers", text.as_str()), ("box fingers", boxes.as_str())] {
            let setup = Setup::new(Scene::from_toml(text, what, Some(dir.clone())).unwrap(), None).unwrap();
            let grip = FrictionGrip::new(&setup, &setup.scene.grasps[4], FrictionSettings::default()).unwrap();
            let props = crate::sim::scene_props(&setup, Some(grip.spec.clone()));
            let away: Vec<f64> = setup.q_start.iter().enumerate().map(|(i, q)| q + 0.3 - 0.1 * i as f64).collect();
            for q0 in [setup.q_start.clone(), away] {
                let mut sim = SimWorld::new(&grip.arm, Some(&props), &q0, WorldOptions::default());
                // rapier has the links' world mass properties from the first step on.
                sim.step();
                let plant = sim.mass_matrix().unwrap();
                let (q, _) = sim.state();
                let d = sim.finger_state().unwrap().map(|(d, _)| d);
                let model = grip.model(&setup, d, None).unwrap();
                let ours = crba(&model, &mut Data::new(&model), &q).clone();
                let rel = (&plant - &ours).amax() / ours.amax();
                assert!(
                    rel <= 1e-12,
                    "{what} at {q:?}: rapier's M differs from the model's by {rel:e} of its largest entry"
                );
            }
        }
    }
}
