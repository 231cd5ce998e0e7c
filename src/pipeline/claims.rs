//! Claims about which grasp is best, checked over the samples of a `robust`
//! study: how often each holds, and the samples that agree with most.

use serde::{Deserialize, Serialize};

use crate::metrics::objective::Objective;
use crate::pipeline::robust::{best_of, Unit, UnitResult};
use crate::planning::{Grasp, Task};

/// A claim: on `task`, `objective` is best at `grasp`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// Task name (file stem).
    pub task: String,
    /// Objective name.
    pub objective: Objective,
    /// Grasp number.
    pub grasp: usize,
}

/// A claims file: TOML `description` and `[[claims]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimsFile {
    /// What the claims are (a paper, a run).
    #[serde(default)]
    pub description: String,
    /// The claims.
    pub claims: Vec<Claim>,
}

/// How often each claim holds over the samples, and the samples that agree with most.
#[derive(Clone, Debug, Serialize)]
pub struct ClaimsReport {
    /// The claims file's description.
    pub description: String,
    /// Samples of the design.
    pub samples: usize,
    /// Per claim.
    pub claims: Vec<ClaimResult>,
    /// How many claims hold in the nominal scene.
    pub nominal_agreement: usize,
    /// `histogram[k]`: samples in which exactly k claims hold.
    pub histogram: Vec<usize>,
    /// The samples that agree with most claims (up to 10, most first, ties by sample index).
    pub best_variants: Vec<VariantAgreement>,
}

/// One claim over the samples.
#[derive(Clone, Debug, Serialize)]
pub struct ClaimResult {
    /// The claim.
    #[serde(flatten)]
    pub claim: Claim,
    /// Whether it holds in the nominal scene.
    pub nominal: bool,
    /// The fraction of samples in which it holds (the claimed grasp is among the best).
    pub holds: f64,
}

/// A sample and the claims it agrees with.
#[derive(Clone, Debug, Serialize)]
pub struct VariantAgreement {
    /// Sample index in the design.
    pub sample: usize,
    /// Claims that hold.
    pub agreement: usize,
    /// Which (indices into the claims).
    pub holding: Vec<usize>,
    /// The variant, key by key.
    pub variant: Vec<(String, String)>,
}

fn claim_holds(tasks: &[Task], grasps: &[Grasp], r: &UnitResult, c: &Claim) -> bool {
    let Some(t) = tasks.iter().position(|x| x.name == c.task) else { return false };
    let Some(g) = grasps.iter().position(|x| x.number == c.grasp) else { return false };
    best_of(&r.outcomes[t], c.objective).contains(&g)
}

/// How often each of `claims` holds over the samples among `units` (their
/// `results`, the nominal first), for the `tasks` and `grasps` they ran.
#[must_use]
pub fn claims_report(
    tasks: &[Task],
    grasps: &[Grasp],
    units: &[Unit],
    results: &[UnitResult],
    description: &str,
    claims: &[Claim],
) -> ClaimsReport {
    let holds = |r: &UnitResult, c: &Claim| claim_holds(tasks, grasps, r, c);
    let samples: Vec<(usize, &UnitResult)> = units
        .iter()
        .zip(results)
        .filter_map(|(u, r)| match u {
            Unit::Sample { index, .. } => Some((*index, r)),
            _ => None,
        })
        .collect();
    let holding: Vec<Vec<usize>> =
        samples.iter().map(|(_, r)| (0..claims.len()).filter(|&c| holds(r, &claims[c])).collect()).collect();
    let mut histogram = vec![0; claims.len() + 1];
    for h in &holding {
        histogram[h.len()] += 1;
    }
    let mut order: Vec<usize> = (0..samples.len()).collect();
    order.sort_by(|&a, &b| holding[b].len().cmp(&holding[a].len()).then(a.cmp(&b)));
    let best_variants = order
        .iter()
        .take(10)
        .map(|&i| VariantAgreement {
            sample: samples[i].0,
            agreement: holding[i].len(),
            holding: holding[i].clone(),
            variant: units
                .iter()
                .find_map(|u| match u {
                    Unit::Sample { index, variant } if *index == samples[i].0 => Some(variant.describe()),
                    _ => None,
                })
                .unwrap_or_default(),
        })
        .collect();
    let n = samples.len().max(1) as f64;
    ClaimsReport {
        description: description.to_string(),
        samples: samples.len(),
        claims: claims
            .iter()
            .enumerate()
            .map(|(c, claim)| ClaimResult {
                claim: claim.clone(),
                nominal: holds(&results[0], claim),
                holds: holding.iter().filter(|h| h.contains(&c)).count() as f64 / n,
            })
            .collect(),
        nominal_agreement: claims.iter().filter(|c| holds(&results[0], c)).count(),
        histogram,
        best_variants,
    }
}
