//! The parallel gripper as three boxes in the tool frame (palm and two fingers),
//! for the opening limit and the table-penetration check of the feasibility filter.
//!
//! Defaults are Baxter's electric gripper as its URDF draws it: finger tips end
//! 5 mm beyond the grasp point, the fingers are 42 mm wide (tip pads) and 113 mm
//! long, the gripper base is a 58 mm cylinder 0.1327 m behind the grasp point,
//! and with the URDF's finger slots the pads open from 16 mm to 57.7 mm
//! (2 × 20.833 mm prismatic stroke). Scenes with wider fingers set `max_opening`.

use nalgebra::{Translation3, Vector3};
use serde::Deserialize;

use crate::spatial::Pose;

/// How the simulation holds the object.
#[derive(Clone, Copy, Debug, Default, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GraspModel {
    /// The object is fixed to the hand where it is when the gripper closes (the paper's setting).
    #[default]
    Fixed,
    /// Two fingers squeeze the object with `force`; it is held by friction `friction` alone.
    Friction,
}

impl GraspModel {
    /// Its name in scenes and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            GraspModel::Fixed => "fixed",
            GraspModel::Friction => "friction",
        }
    }
}

impl std::str::FromStr for GraspModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "fixed" => Ok(GraspModel::Fixed),
            "friction" => Ok(GraspModel::Friction),
            _ => Err(format!("'{s}' is not a grasp model: fixed or friction")),
        }
    }
}

/// Where the pads touch the object at a grasp: the pad-object contact rectangles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PadPatch {
    /// The object's width between the pads (m).
    pub width: f64,
    /// The rectangle's side along tool x (the finger width on the object, m).
    pub side_x: f64,
    /// Its side along tool z (the finger length on the object, m).
    pub side_z: f64,
    /// The rectangles' midpoint in the tool frame (on the tool's y axis at y = 0).
    pub centre: Vector3<f64>,
}

/// A pad touches the solid where the surface lies within this distance of the
/// pad's plane (m): [`Gripper::patch_on`].
pub const TOUCH: f64 = 1e-6;

/// Lines along the closing axis over a pad's footprint, across its width and
/// along its length, in [`Gripper::patch_on`].
pub const PATCH_GRID: (usize, usize) = (9, 25);

/// A line of [`Gripper::patch_on`]'s grid: its tool x and z, and where it
/// enters the solid first and leaves it last along tool y (`None`: it misses).
type GridLine = (f64, f64, Option<(f64, f64)>);

/// Bisection steps refining each edge of a contact patch (a grid step over 2^30).
const BISECTIONS: usize = 30;

/// Golden-section steps locating a curved surface's extreme between two grid
/// lines (the interval shrinks by 0.618 each: 1e-9 of a grid step after 45).
const GOLDEN_STEPS: usize = 45;

/// The largest value of `f` on `[a, b]` by golden-section search (`f` taken
/// as unimodal there), and where: `(u, f(u))`.
fn golden_max(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..GOLDEN_STEPS {
        if fc >= fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    if fc >= fd {
        (c, fc)
    } else {
        (d, fd)
    }
}

/// `[gripper]` of a scene. Lengths in m, tool-frame axes (x across the finger width, y closing, z approach).
/// The opening range and the boxes are required: no robot's hand is assumed
/// ([`Gripper::default`] is Baxter's, a placeholder for a scene without `[gripper]`,
/// which [`crate::planning::Scene::require_gripper`] refuses where a hand is needed).
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Gripper {
    /// How the simulation holds the object (`fixed`, the default, or `friction`).
    #[serde(default)]
    pub model: GraspModel,
    /// Squeeze force of each finger (N); required by the friction model and the grip objective.
    #[serde(default)]
    pub force: Option<f64>,
    /// Friction coefficient between the pads and the object; required likewise.
    #[serde(default)]
    pub friction: Option<f64>,
    /// Mass of one finger in the simulation (kg) when the URDF has no finger links of its own
    /// (`finger_links`); default 0.05.
    #[serde(default = "default_finger_mass")]
    pub finger_mass: f64,
    /// The URDF's two finger links (closing along tool +y and −y): the simulated fingers
    /// take their mass and inertia (with the links below them) from these.
    #[serde(default)]
    pub finger_links: Option<[String; 2]>,
    /// The hand's mass (kg) for a URDF that lacks it: carried by the tool frame
    /// as a payload (with `com` and `inertia`), like the object. `None`: the URDF's links are the hand.
    #[serde(default)]
    pub mass: Option<f64>,
    /// The hand's CoM in the tool frame (m); default the palm box's centre.
    #[serde(default)]
    pub com: Option<[f64; 3]>,
    /// The hand's inertia about its CoM, tool axes, `[ixx, iyy, izz, ixy, ixz, iyz]`
    /// (kg·m²); default a uniform box of the palm's size.
    #[serde(default)]
    pub inertia: Option<[f64; 6]>,
    /// Widest gap between the finger pads.
    pub max_opening: f64,
    /// Narrowest gap (fingers closed).
    pub min_opening: f64,
    /// One finger's box: width (tool x), thickness (tool y), length (tool z).
    pub finger: [f64; 3],
    /// Tool z of the finger tips (> 0: beyond the grasp point).
    pub finger_tip: f64,
    /// The palm's box (tool x, y, z).
    pub palm: [f64; 3],
    /// Tool z of the palm box's centre (< 0: behind the grasp point).
    pub palm_center: f64,
}

fn default_finger_mass() -> f64 {
    0.05
}

impl Default for Gripper {
    fn default() -> Self {
        Gripper {
            model: GraspModel::Fixed,
            force: None,
            friction: None,
            finger_mass: default_finger_mass(),
            finger_links: None,
            mass: None,
            com: None,
            inertia: None,
            max_opening: 0.0577,
            min_opening: 0.016,
            finger: [0.042, 0.01, 0.113],
            finger_tip: 0.005,
            palm: [0.058, 0.1, 0.058],
            palm_center: -0.1327,
        }
    }
}

/// One box of the gripper: half extents and its pose in the tool frame.
#[derive(Clone, Debug, PartialEq)]
pub struct GripperPart {
    /// `palm`, `finger +y` or `finger -y`.
    pub name: &'static str,
    /// Half edge lengths (m).
    pub half_extents: Vector3<f64>,
    /// The box's pose in the tool frame.
    pub tool_from_part: Pose,
}

impl Gripper {
    /// Check the numbers; `Err(field, reason)`.
    pub(crate) fn validate(&self) -> Result<(), (&'static str, String)> {
        let all = [self.max_opening, self.min_opening, self.finger_tip, self.palm_center];
        if all.iter().chain(&self.finger).chain(&self.palm).any(|x| !x.is_finite()) {
            return Err(("gripper", format!("every value must be a finite number, got {self:?}")));
        }
        if !(self.min_opening >= 0.0 && self.max_opening > self.min_opening) {
            return Err((
                "gripper.max_opening",
                format!(
                    "need 0 <= min_opening < max_opening, got min {} m, max {} m",
                    self.min_opening, self.max_opening
                ),
            ));
        }
        for (field, value) in [("gripper.force", self.force), ("gripper.friction", self.friction)] {
            if let Some(x) = value {
                if !(x.is_finite() && x > 0.0) {
                    return Err((field, format!("must be positive, got {x:?}")));
                }
            }
        }
        if !(self.finger_mass.is_finite() && self.finger_mass > 0.0) {
            return Err(("gripper.finger_mass", format!("must be positive (kg), got {:?}", self.finger_mass)));
        }
        if let Some(m) = self.mass {
            if !(m.is_finite() && m > 0.0) {
                return Err(("gripper.mass", format!("must be positive (kg), got {m:?}")));
            }
        }
        if self.mass.is_none() && (self.com.is_some() || self.inertia.is_some()) {
            return Err((
                "gripper.mass",
                "missing: com and inertia describe the hand's mass, which is not given".into(),
            ));
        }
        if let Some(c) = self.com {
            if c.iter().any(|x| !x.is_finite()) {
                return Err(("gripper.com", format!("every value must be a finite number, got {c:?}")));
            }
        }
        if let Some(p) = self.hand_payload("tool") {
            crate::model::urdf::check_inertia(&p.inertia_com).map_err(|r| ("gripper.inertia", r))?;
        }
        if self.model == GraspModel::Friction {
            if self.force.is_none() {
                return Err(("gripper.force", "missing: the friction model needs the squeeze force (N)".into()));
            }
            if self.friction.is_none() {
                return Err((
                    "gripper.friction",
                    "missing: the friction model needs the pads' friction coefficient".into(),
                ));
            }
        }
        if self.finger.iter().chain(&self.palm).any(|&x| x <= 0.0) {
            return Err((
                "gripper.finger",
                format!("box sizes must be positive (m), got finger {:?}, palm {:?}", self.finger, self.palm),
            ));
        }
        Ok(())
    }

    /// The hand as a payload of `tool` (`None` without `mass`): `com` and
    /// `inertia` as given, else the palm box's centre and a uniform box of its size.
    #[must_use]
    pub fn hand_payload(&self, tool: &str) -> Option<crate::model::Payload> {
        let mass = self.mass?;
        let com = self.com.unwrap_or([0.0, 0.0, self.palm_center]);
        let frame_from_com =
            Pose::from_parts(Translation3::new(com[0], com[1], com[2]), nalgebra::Rotation3::identity());
        let inertia_com = match self.inertia {
            Some([xx, yy, zz, xy, xz, yz]) => nalgebra::Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
            None => crate::spatial::SpatialInertia::uniform_box(mass, Vector3::from(self.palm)).inertia_com(),
        };
        Some(crate::model::Payload { frame: tool.to_string(), frame_from_com, mass, inertia_com })
    }

    /// The pad-object contact at `grasp` on a box of edge lengths `size`: the
    /// width between the pads and the overlap of each pad (the finger's width
    /// along tool x, its length along tool z up to its tip) with the object.
    /// `None` when the pads would not touch it.
    #[must_use]
    pub fn patch(&self, grasp: &crate::planning::Grasp, size: &Vector3<f64>) -> Option<PadPatch> {
        let (ylo, yhi) = grasp.chord(size, 1)?;
        let (xlo, xhi) = grasp.chord(size, 0)?;
        let (zlo, zhi) = grasp.chord(size, 2)?;
        let [fw, _, fl] = self.finger;
        let overlap = |a: f64, b: f64, c: f64, d: f64| (a.max(c), b.min(d));
        let (x0, x1) = overlap(-fw / 2.0, fw / 2.0, xlo, xhi);
        let (z0, z1) = overlap(self.finger_tip - fl, self.finger_tip, zlo, zhi);
        (x1 > x0 && z1 > z0).then(|| PadPatch {
            width: yhi - ylo,
            side_x: x1 - x0,
            side_z: z1 - z0,
            centre: Vector3::new((x0 + x1) / 2.0, (ylo + yhi) / 2.0, (z0 + z1) / 2.0),
        })
    }

    /// The pad-object contact at `grasp` on any solid (`query`, in the object
    /// frame), from its real geometry: the pads close along tool y over their
    /// footprint (the finger's width along tool x, its length along tool z up
    /// to its tip) and stop where the solid first meets them; each pad's
    /// contact is the part of the solid within `TOUCH` (1 µm) of that plane (a
    /// rectangle on a flat face, a line along a cylinder, a point on a sphere),
    /// found on a `PATCH_GRID` (9 x 25) of lines along y and its edges refined by
    /// bisection. The patch reported is the pad's with the smaller
    /// half-diagonal (the weaker in torsion); its centre is the two pads'
    /// midpoint. `None` when no line of the footprint meets the solid.
    #[must_use]
    pub fn patch_on(
        &self,
        grasp: &crate::planning::Grasp,
        query: &crate::engine::solid::SolidQuery,
    ) -> Option<PadPatch> {
        let [fw, _, fl] = self.finger;
        let (x0, x1, z0, z1) = (-fw / 2.0, fw / 2.0, self.finger_tip - fl, self.finger_tip);
        let x = grasp.object_from_grasp;
        let dir = x.rotation * Vector3::y();
        let reach = self.max_opening.max(fw).max(fl);
        // The solid's first surface met by the +y pad (largest exit along y) and the -y pad (smallest entry).
        let extremes = |px: f64, pz: f64| -> Option<(f64, f64)> {
            let origin = (x * nalgebra::Point3::new(px, 0.0, pz)).coords;
            let chords = query.chords(&origin, &dir, reach);
            let lo = chords.iter().map(|c| c.enter).fold(f64::INFINITY, f64::min);
            let hi = chords.iter().map(|c| c.leave).fold(f64::NEG_INFINITY, f64::max);
            (!chords.is_empty()).then_some((lo, hi))
        };
        let (nx, nz) = PATCH_GRID;
        let at = |i: usize, n: usize, a: f64, b: f64| a + (b - a) * i as f64 / (n - 1) as f64;
        let grid: Vec<GridLine> = (0..nz)
            .flat_map(|k| (0..nx).map(move |i| (i, k)))
            .map(|(i, k)| {
                let (px, pz) = (at(i, nx, x0, x1), at(k, nz, z0, z1));
                (px, pz, extremes(px, pz))
            })
            .collect();
        let (dx, dz) = ((x1 - x0) / (nx - 1) as f64, (z1 - z0) / (nz - 1) as f64);
        // Each pad's stop: the grid's best line, then the surface's extreme between
        // grid lines (a curved side's) by golden-section search along x, then z.
        let reach_of = |sign: f64, px: f64, pz: f64| {
            extremes(px, pz).map_or(f64::NEG_INFINITY, |(lo, hi)| if sign > 0.0 { hi } else { -lo })
        };
        let stop = |sign: f64| -> Option<(f64, f64, f64)> {
            let best =
                grid.iter().map(|(px, pz, _)| (*px, *pz, reach_of(sign, *px, *pz))).max_by(|a, b| a.2.total_cmp(&b.2));
            let (mut px, mut pz, mut top) = best.filter(|b| b.2.is_finite())?;
            for _ in 0..2 {
                for along_x in [true, false] {
                    let (c, h, lo, hi) = if along_x { (px, dx, x0, x1) } else { (pz, dz, z0, z1) };
                    let at = |u: f64| if along_x { reach_of(sign, u, pz) } else { reach_of(sign, px, u) };
                    let (u, v) = golden_max(at, (c - h).max(lo), (c + h).min(hi));
                    if v > top {
                        top = v;
                        if along_x {
                            px = u;
                        } else {
                            pz = u;
                        }
                    }
                }
            }
            Some((sign * top, px, pz))
        };
        let (plus, minus) = (stop(1.0)?, stop(-1.0)?);
        // One pad's contact rectangle (x_lo, x_hi, z_lo, z_hi): the grid lines within
        // TOUCH of its stop and the stop's own line, each outermost one's edge by bisection.
        let rectangle = |sign: f64, (stop, sx, sz): (f64, f64, f64)| -> (f64, f64, f64, f64) {
            let on_line = |e: Option<(f64, f64)>| {
                e.is_some_and(|(lo, hi)| if sign > 0.0 { hi >= stop - TOUCH } else { lo <= stop + TOUCH })
            };
            let touches = |px: f64, pz: f64| on_line(extremes(px, pz));
            let on: Vec<(f64, f64)> = grid
                .iter()
                .filter(|(_, _, e)| on_line(*e))
                .map(|(px, pz, _)| (*px, *pz))
                .chain(std::iter::once((sx, sz)))
                .collect();
            // From `inside`, grid steps along `step` while the pad still touches (within
            // the footprint), then the edge between the last step on and the next off.
            let edge = |inside: (f64, f64), step: (f64, f64)| -> (f64, f64) {
                let next = |p: (f64, f64)| ((p.0 + step.0).clamp(x0, x1), (p.1 + step.1).clamp(z0, z1));
                let mut a = inside;
                for _ in 0..nx.max(nz) {
                    let b = next(a);
                    if b == a || !touches(b.0, b.1) {
                        break;
                    }
                    a = b;
                }
                let mut b = next(a);
                if b == a {
                    return a;
                }
                for _ in 0..BISECTIONS {
                    let m = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
                    if touches(m.0, m.1) {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                a
            };
            let pick = |key: &dyn Fn(&(f64, f64)) -> f64| {
                on.iter().copied().max_by(|a, b| key(a).total_cmp(&key(b))).unwrap_or((sx, sz))
            };
            let x_hi = edge(pick(&|p| p.0), (dx, 0.0)).0;
            let x_lo = edge(pick(&|p| -p.0), (-dx, 0.0)).0;
            let z_hi = edge(pick(&|p| p.1), (0.0, dz)).1;
            let z_lo = edge(pick(&|p| -p.1), (0.0, -dz)).1;
            (x_lo, x_hi, z_lo, z_hi)
        };
        let (p, m) = (rectangle(1.0, plus), rectangle(-1.0, minus));
        let (plus, minus) = (plus.0, minus.0);
        let sides = |r: (f64, f64, f64, f64)| (r.1 - r.0, r.3 - r.2);
        let (sp, sm) = (sides(p), sides(m));
        let (side_x, side_z) = if sp.0.hypot(sp.1) <= sm.0.hypot(sm.1) { sp } else { sm };
        let mid = |r: (f64, f64, f64, f64)| ((r.0 + r.1) / 2.0, (r.2 + r.3) / 2.0);
        let (cp, cm) = (mid(p), mid(m));
        Some(PadPatch {
            width: plus - minus,
            side_x,
            side_z,
            centre: Vector3::new((cp.0 + cm.0) / 2.0, (plus + minus) / 2.0, (cp.1 + cm.1) / 2.0),
        })
    }

    /// A finger's pad box: its edge lengths (tool axes) and the tool z of its centre.
    #[must_use]
    pub fn pad_box(&self) -> (Vector3<f64>, f64) {
        let [w, t, l] = self.finger;
        (Vector3::new(w, t, l), self.finger_tip - l / 2.0)
    }

    /// The squeeze force and friction of the grip objective, if the scene gives both.
    #[must_use]
    pub fn grip(&self) -> Option<(f64, f64)> {
        Some((self.force?, self.friction?))
    }

    /// Palm and fingers with the pads `opening` apart.
    #[must_use]
    pub fn parts(&self, opening: f64) -> [GripperPart; 3] {
        let [fw, ft, fl] = self.finger;
        let fz = self.finger_tip - fl / 2.0;
        let fy = opening / 2.0 + ft / 2.0;
        let half = Vector3::new(fw, ft, fl) / 2.0;
        let at = |x: f64, y: f64, z: f64| Pose::from_parts(Translation3::new(x, y, z), nalgebra::Rotation3::identity());
        [
            GripperPart {
                name: "palm",
                half_extents: Vector3::from(self.palm) / 2.0,
                tool_from_part: at(0.0, 0.0, self.palm_center),
            },
            GripperPart { name: "finger +y", half_extents: half, tool_from_part: at(0.0, fy, fz) },
            GripperPart { name: "finger -y", half_extents: half, tool_from_part: at(0.0, -fy, fz) },
        ]
    }
}
