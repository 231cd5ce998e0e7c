//! Uncertain scenes: what `robust --vary` may change, a sample design over it,
//! and one sample (a *variant*) applied to a scene and its tasks.
//!
//! Keys (a spread `KEY=S` is uniform within ±S; a choice `KEY={a|b|...}` is
//! drawn evenly from its entries):
//!
//! | key | kind | what it changes |
//! |---|---|---|
//! | `object.position` | spread (m) | the CoM in x and y (two independent draws), on the table |
//! | `object.yaw_deg` | spread or choice (deg) | the object turned about the vertical through its CoM (the grasps turn with it) |
//! | `object.mass` | spread (relative, < 1) | mass and inertia scaled by 1 + δ |
//! | `task.duration` | spread (relative, < 1) | every segment's duration scaled by 1 + δ |
//! | `task.time_law` | choice | every segment's time law |
//! | `start` | spread (rad) | every start angle, an independent draw each, clamped to the joint's limits |
//! | `gravity` | choice of `on`, `off` | gravity |
//! | `ik.null_space_gain` | spread (relative, < 1) | the null-space gain scaled by 1 + δ |
//!
//! The design is a scrambled Sobol sequence (Owen scrambling by hashing, Burley
//! 2020, the `sobol_burley` crate): deterministic for a seed, each dimension
//! stratified, at most 2¹⁶ samples and 256 dimensions.

use serde::{Deserialize, Serialize};

use crate::planning::TimeLaw;

/// What a `--vary` entry changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum VaryKey {
    /// `object.position` (m, x and y).
    ObjectPosition,
    /// `object.yaw_deg` (deg).
    ObjectYawDeg,
    /// `object.mass` (relative).
    ObjectMass,
    /// `task.duration` (relative).
    TaskDuration,
    /// `task.time_law` (choice).
    TaskTimeLaw,
    /// `start` (rad, every joint).
    Start,
    /// `gravity` (choice of on, off).
    Gravity,
    /// `ik.null_space_gain` (relative).
    NullSpaceGain,
}

impl VaryKey {
    const ALL: [VaryKey; 8] = [
        VaryKey::ObjectPosition,
        VaryKey::ObjectYawDeg,
        VaryKey::ObjectMass,
        VaryKey::TaskDuration,
        VaryKey::TaskTimeLaw,
        VaryKey::Start,
        VaryKey::Gravity,
        VaryKey::NullSpaceGain,
    ];

    /// Its name in `--vary`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            VaryKey::ObjectPosition => "object.position",
            VaryKey::ObjectYawDeg => "object.yaw_deg",
            VaryKey::ObjectMass => "object.mass",
            VaryKey::TaskDuration => "task.duration",
            VaryKey::TaskTimeLaw => "task.time_law",
            VaryKey::Start => "start",
            VaryKey::Gravity => "gravity",
            VaryKey::NullSpaceGain => "ik.null_space_gain",
        }
    }

    fn relative(self) -> bool {
        matches!(self, VaryKey::ObjectMass | VaryKey::TaskDuration | VaryKey::NullSpaceGain)
    }
}

/// How a key varies.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Spread {
    /// Uniform within ±the value.
    Uniform(f64),
    /// One of the entries, drawn evenly.
    Choice(Vec<String>),
}

/// One `--vary` entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vary {
    /// What it changes.
    pub key: VaryKey,
    /// How.
    pub spread: Spread,
}

/// Parse `--vary`: `KEY=SPREAD` or `KEY={a|b|...}` entries separated by commas.
pub fn parse_vary(s: &str) -> Result<Vec<Vary>, String> {
    let mut out: Vec<Vary> = Vec::new();
    for entry in split_top(s) {
        let entry = entry.trim();
        let (k, v) = entry.split_once('=').ok_or_else(|| format!("'{entry}': expected KEY=SPREAD or KEY={{a|b}}"))?;
        let key = VaryKey::ALL.into_iter().find(|x| x.name() == k.trim()).ok_or_else(|| {
            let names: Vec<&str> = VaryKey::ALL.iter().map(|x| x.name()).collect();
            format!("'{}' is not a key of --vary: {}", k.trim(), names.join(", "))
        })?;
        if out.iter().any(|x| x.key == key) {
            return Err(format!("'{}' is varied twice", key.name()));
        }
        let v = v.trim();
        let spread = if let Some(inner) = v.strip_prefix('{').and_then(|x| x.strip_suffix('}')) {
            let items: Vec<String> = inner.split('|').map(|x| x.trim().to_string()).collect();
            if items.iter().any(String::is_empty) {
                return Err(format!("{}: an empty entry in '{v}'", key.name()));
            }
            Spread::Choice(items)
        } else {
            let x: f64 = v
                .parse()
                .ok()
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| format!("{}: '{v}' is not a number", key.name()))?;
            Spread::Uniform(x)
        };
        check(key, &spread)?;
        out.push(Vary { key, spread });
    }
    if out.is_empty() {
        return Err("--vary names nothing to vary".into());
    }
    out.sort_by_key(|v| v.key);
    Ok(out)
}

/// Split at commas outside braces.
fn split_top(s: &str) -> Vec<&str> {
    let (mut depth, mut start, mut out) = (0i32, 0usize, Vec::new());
    for (i, c) in s.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out.into_iter().filter(|x| !x.trim().is_empty()).collect()
}

fn check(key: VaryKey, spread: &Spread) -> Result<(), String> {
    let name = key.name();
    match (key, spread) {
        (VaryKey::TaskTimeLaw, Spread::Choice(items)) => {
            for i in items {
                parse_law(i).map_err(|e| format!("{name}: {e}"))?;
            }
            Ok(())
        }
        (VaryKey::Gravity, Spread::Choice(items)) => match items.iter().find(|i| *i != "on" && *i != "off") {
            Some(bad) => Err(format!("{name}: '{bad}' is neither on nor off")),
            None => Ok(()),
        },
        (VaryKey::TaskTimeLaw | VaryKey::Gravity, Spread::Uniform(_)) => {
            Err(format!("{name} is a choice: write {name}={{a|b}}"))
        }
        (VaryKey::ObjectYawDeg, Spread::Choice(items)) => {
            for i in items {
                i.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| format!("{name}: '{i}' is not an angle in degrees"))?;
            }
            Ok(())
        }
        (_, Spread::Choice(_)) => Err(format!("{name} is a spread: write {name}=SPREAD")),
        (_, Spread::Uniform(x)) if *x < 0.0 => Err(format!("{name}: the spread must be non-negative, got {x:?}")),
        (k, Spread::Uniform(x)) if k.relative() && *x >= 1.0 => {
            Err(format!("{name}: a relative spread must be below 1 (the value would reach 0), got {x:?}"))
        }
        _ => Ok(()),
    }
}

fn parse_law(s: &str) -> Result<TimeLaw, String> {
    match s {
        "minimum_jerk" => Ok(TimeLaw::MinimumJerk),
        "cubic" => Ok(TimeLaw::Cubic),
        _ => Err(format!("'{s}' is not a time law: minimum_jerk or cubic")),
    }
}

/// One draw of every varied key (nothing for keys not varied).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    /// CoM displacement in x and y (m).
    pub position: Option<[f64; 2]>,
    /// Turn about the vertical (deg).
    pub yaw_deg: Option<f64>,
    /// Mass and inertia factor.
    pub mass_factor: Option<f64>,
    /// Duration factor.
    pub duration_factor: Option<f64>,
    /// Time law of every segment.
    pub time_law: Option<TimeLaw>,
    /// Start angle offsets, one per joint (rad).
    pub start: Option<Vec<f64>>,
    /// Gravity on or off.
    pub gravity: Option<bool>,
    /// Null-space gain factor.
    pub null_space_gain_factor: Option<f64>,
}

impl Variant {
    /// The variant as `key = value` pairs, for reports.
    #[must_use]
    pub fn describe(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        let f = |x: f64| format!("{x:.6}");
        if let Some([x, y]) = self.position {
            out.push(("object.position".into(), format!("{}, {}", f(x), f(y))));
        }
        if let Some(x) = self.yaw_deg {
            out.push(("object.yaw_deg".into(), f(x)));
        }
        if let Some(x) = self.mass_factor {
            out.push(("object.mass".into(), format!("x{}", f(x))));
        }
        if let Some(x) = self.duration_factor {
            out.push(("task.duration".into(), format!("x{}", f(x))));
        }
        if let Some(l) = self.time_law {
            out.push(("task.time_law".into(), if l == TimeLaw::Cubic { "cubic" } else { "minimum_jerk" }.into()));
        }
        if let Some(s) = &self.start {
            out.push(("start".into(), s.iter().map(|x| f(*x)).collect::<Vec<_>>().join(", ")));
        }
        if let Some(g) = self.gravity {
            out.push(("gravity".into(), if g { "on" } else { "off" }.into()));
        }
        if let Some(x) = self.null_space_gain_factor {
            out.push(("ik.null_space_gain".into(), format!("x{}", f(x))));
        }
        out
    }
}

/// The number of design dimensions `vary` needs with `joints` start angles.
#[must_use]
pub fn dimensions(vary: &[Vary], joints: usize) -> usize {
    vary.iter()
        .map(|v| match v.key {
            VaryKey::ObjectPosition => 2,
            VaryKey::Start => joints,
            _ => 1,
        })
        .sum()
}

/// The variant of design point `u` (one number in [0, 1) per dimension, in the
/// order of [`dimensions`]) for an arm of `joints` start angles.
#[must_use]
pub fn variant_at(vary: &[Vary], joints: usize, u: &[f64]) -> Variant {
    let mut v = Variant::default();
    let mut it = u.iter().copied();
    let mut next = || it.next().unwrap_or(0.5);
    for entry in vary {
        match &entry.spread {
            Spread::Uniform(s) => {
                let mut draw = || s * (2.0 * next() - 1.0);
                match entry.key {
                    VaryKey::ObjectPosition => v.position = Some([draw(), draw()]),
                    VaryKey::ObjectYawDeg => v.yaw_deg = Some(draw()),
                    VaryKey::ObjectMass => v.mass_factor = Some(1.0 + draw()),
                    VaryKey::TaskDuration => v.duration_factor = Some(1.0 + draw()),
                    VaryKey::NullSpaceGain => v.null_space_gain_factor = Some(1.0 + draw()),
                    VaryKey::Start => v.start = Some((0..joints).map(|_| draw()).collect()),
                    VaryKey::TaskTimeLaw | VaryKey::Gravity => {}
                }
            }
            Spread::Choice(items) => {
                let pick = &items[((next() * items.len() as f64) as usize).min(items.len() - 1)];
                match entry.key {
                    VaryKey::ObjectYawDeg => v.yaw_deg = pick.parse().ok(),
                    VaryKey::TaskTimeLaw => v.time_law = parse_law(pick).ok(),
                    VaryKey::Gravity => v.gravity = Some(pick == "on"),
                    _ => {}
                }
            }
        }
    }
    v
}

/// The first `n` points of the scrambled Sobol design in `d` dimensions for `seed`.
#[must_use]
pub fn design(n: usize, d: usize, seed: u32) -> Vec<Vec<f64>> {
    (0..n).map(|i| (0..d).map(|k| f64::from(sobol_burley::sample(i as u32, k as u32, seed))).collect()).collect()
}
