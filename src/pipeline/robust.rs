//! Grasp choice under an uncertain scene: every grasp of every task evaluated
//! on scene variants (the nominal scene, one-at-a-time variations for the
//! sensitivity table, and the samples of a scrambled Sobol design,
//! [`crate::planning::variation`]), then, per task, statistics over the
//! samples.
//!
//! The work is a list of *units*, one scene variant each, in a fixed order:
//! unit 0 the nominal scene, then the one-at-a-time variants (per varied key
//! in key order: a spread at −S, −S/2, +S/2, +S applied to all the key's
//! dimensions at once; a choice at each of its entries), then the samples.
//! A shard evaluates the units whose index is K − 1 modulo N; a unit's raw
//! results ([`UnitResult`]: status and un-normalised objective values per task
//! and grasp) are all the statistics need, so shards merge into exactly the
//! single-machine report.
//!
//! Per task ([`robust_report`]), over the samples:
//! - per grasp and metric: mean, standard deviation, 5/50/95 % quantiles over
//!   the samples where the grasp is feasible; the probability of being
//!   infeasible, in total and by status;
//! - per grasp and objective, `p_best`: the probability of being best (max
//!   TOV, least of the others) among the sample's feasible grasps, ties split
//!   evenly, over the samples with at least one feasible grasp (the others are
//!   counted in `p_no_feasible`); `p_front`: of being on the sample's Pareto
//!   front of the chosen objectives' costs;
//! - per grasp, the weighted cost `Σ w_k c_k / Σ w_k` of the chosen objectives'
//!   costs normalised in that sample (`1 − v/max` for TOV, `v/max` for the
//!   others, max over the sample's feasible grasps; an infeasible grasp costs
//!   1), its expectation as a utility `1 − E[cost]` and its CVaR at 90 %; the
//!   robust choices are the grasp of the largest expected utility and the one of
//!   the least CVaR, beside the nominal scene's weighted-sum choice;
//! - per objective, Kendall's τ-b of each sample's ranking of the grasps
//!   against the nominal scene's (over the grasps feasible in both);
//! - the sensitivity table: per varied key and objective, the mean over the
//!   key's one-at-a-time variants of `(1 − τ_b)/2` against the nominal ranking
//!   (0: the key leaves the ranking as it is; 1: reverses it).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::metrics::objective::{best, largest, Objective, Values};
use crate::metrics::pareto::pareto_ranks;
use crate::metrics::stats::{cvar, kendall_tau_b, mean_std, quantile};
use crate::planning::variation::{design, dimensions, variant_at, Spread, Variant, Vary};

/// Which checks make a grasp infeasible.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Feasibility {
    /// The feasibility filter of `pareto` (gripper width, collisions, velocity
    /// and torque limits, and the pipeline's own failures).
    Filter,
    /// Only the pipeline's failures (IK, joint limits), as `evaluate` does (the
    /// paper's PyKDL checked neither torque limits nor collisions).
    Pipeline,
}

/// A grasp on one task in one variant: its status and raw objective values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Raw {
    /// `ok` or the first failed check's label.
    pub status: String,
    /// Every objective's value when feasible (grip load NaN without a grip model).
    pub values: Option<Values>,
}

/// One unit's results: `[task][grasp]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnitResult {
    /// The unit's index.
    pub index: usize,
    /// Per task, per grasp.
    pub outcomes: Vec<Vec<Raw>>,
}

/// What a unit is.
#[derive(Clone, Debug, PartialEq)]
pub enum Unit {
    /// The scene as given.
    Nominal,
    /// One key varied alone, to a level.
    OneAtATime {
        /// Index into the vary list.
        entry: usize,
        /// The variant.
        variant: Variant,
    },
    /// A design sample.
    Sample {
        /// Its index in the design.
        index: usize,
        /// The variant.
        variant: Variant,
    },
}

impl Unit {
    /// The scene variant it evaluates.
    #[must_use]
    pub fn variant(&self) -> Variant {
        match self {
            Unit::Nominal => Variant::default(),
            Unit::OneAtATime { variant, .. } | Unit::Sample { variant, .. } => variant.clone(),
        }
    }
}

/// Every unit of a study: nominal, one-at-a-time variants, then `samples` design points.
#[must_use]
pub fn units(vary: &[Vary], joints: usize, samples: usize, seed: u32) -> Vec<Unit> {
    let mut out = vec![Unit::Nominal];
    for (e, v) in vary.iter().enumerate() {
        let single = std::slice::from_ref(v);
        let d = dimensions(single, joints);
        let levels: Vec<Vec<f64>> = match &v.spread {
            // u = 0, 0.25, 0.75, 1 map to −S, −S/2, +S/2, +S.
            Spread::Uniform(_) => [0.0, 0.25, 0.75, 1.0].iter().map(|&u| vec![u; d]).collect(),
            Spread::Choice(items) => (0..items.len()).map(|i| vec![(i as f64 + 0.5) / items.len() as f64; d]).collect(),
        };
        out.extend(levels.iter().map(|u| Unit::OneAtATime { entry: e, variant: variant_at(single, joints, u) }));
    }
    let d = dimensions(vary, joints);
    out.extend(
        design(samples, d, seed)
            .iter()
            .enumerate()
            .map(|(i, u)| Unit::Sample { index: i, variant: variant_at(vary, joints, u) }),
    );
    out
}

/// Statistics of one metric over the samples where a grasp is feasible.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spread5 {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// 5 % quantile.
    pub q05: f64,
    /// Median.
    pub q50: f64,
    /// 95 % quantile.
    pub q95: f64,
}

impl Spread5 {
    fn of(x: &[f64]) -> Spread5 {
        let (mean, std) = mean_std(x);
        Spread5 { mean, std, q05: quantile(x, 0.05), q50: quantile(x, 0.5), q95: quantile(x, 0.95) }
    }
}

/// One grasp's statistics on one task.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraspStats {
    /// Grasp number.
    pub grasp: usize,
    /// Its label.
    pub label: String,
    /// Its status in the nominal scene.
    pub nominal_status: String,
    /// Its raw values in the nominal scene, by objective name.
    pub nominal: BTreeMap<String, f64>,
    /// Per metric (by objective name) over the samples where it is feasible.
    pub metrics: BTreeMap<String, Spread5>,
    /// The probability of being infeasible.
    pub p_infeasible: f64,
    /// The probability of each failed status.
    pub p_infeasible_by_status: BTreeMap<String, f64>,
    /// The probability of being best, by objective name.
    pub p_best: BTreeMap<String, f64>,
    /// The probability of being on the Pareto front of the chosen objectives.
    pub p_front: f64,
    /// `1 − E[weighted cost]`.
    pub expected_utility: f64,
    /// CVaR at 90 % of the weighted cost.
    pub cvar90_cost: f64,
}

/// Kendall's τ-b of the samples' rankings against the nominal's, for one objective.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RankAgreement {
    /// Mean τ-b over the samples where it is defined.
    pub mean: f64,
    /// 5 % quantile.
    pub q05: f64,
    /// Median.
    pub q50: f64,
    /// Samples where it is defined (at least two grasps feasible in both, not all tied).
    pub samples: usize,
}

/// One varied key's effect on each objective's ranking.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The key.
    pub key: String,
    /// By objective name: mean `(1 − τ_b)/2` of its one-at-a-time variants against the nominal ranking.
    pub ranking_change: BTreeMap<String, f64>,
}

/// The study of one task.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobustReport {
    /// Task name.
    pub task: String,
    /// `scene`, `dense`, or the candidate file.
    pub grasp_set: String,
    /// Samples of the design.
    pub samples: usize,
    /// The design's seed.
    pub seed: u32,
    /// The design.
    pub design: String,
    /// The `--vary` entries as given.
    pub vary: String,
    /// Which checks make a grasp infeasible.
    pub feasibility: Feasibility,
    /// The chosen objectives.
    pub objectives: Vec<Objective>,
    /// Their weights.
    pub weights: Vec<f64>,
    /// The fraction of samples with no feasible grasp.
    pub p_no_feasible: f64,
    /// The nominal scene's weighted-sum choice.
    pub nominal_choice: Option<usize>,
    /// The grasp of the largest expected utility.
    pub robust_choice_expected_utility: Option<usize>,
    /// The grasp of the least CVaR at 90 % of the weighted cost.
    pub robust_choice_cvar90: Option<usize>,
    /// Per objective name.
    pub rank_agreement: BTreeMap<String, RankAgreement>,
    /// Per varied key.
    pub sensitivity: Vec<Sensitivity>,
    /// Per objective name, the key that moves its ranking most.
    pub most_sensitive_key: BTreeMap<String, String>,
    /// Every grasp.
    pub grasps: Vec<GraspStats>,
}

/// What [`robust_report`] needs besides the units' results.
pub struct StudyContext<'a> {
    /// Task index.
    pub task: usize,
    /// Task name.
    pub task_name: &'a str,
    /// Grasp numbers and labels.
    pub grasps: &'a [(usize, String)],
    /// The varied keys.
    pub vary: &'a [Vary],
    /// `--vary` as given.
    pub vary_text: &'a str,
    /// The units (as [`units`] made them).
    pub units: &'a [Unit],
    /// Samples and seed.
    pub samples: usize,
    /// Seed.
    pub seed: u32,
    /// `scene`, `dense`, or the file.
    pub grasp_set: &'a str,
    /// The checks.
    pub feasibility: Feasibility,
    /// Chosen objectives.
    pub objectives: &'a [Objective],
    /// Their weights.
    pub weights: &'a [f64],
    /// Whether the scene has a grip model (the grip metric exists).
    pub grip: bool,
}

/// The keys of a map by objective name in the objectives' order (tov, tme, tem, grip).
#[must_use]
pub fn in_objective_order<V>(map: &BTreeMap<String, V>) -> Vec<String> {
    Objective::ALL.iter().map(|o| o.name().to_string()).filter(|n| map.contains_key(n)).collect()
}

/// Normalised costs of the feasible grasps of one unit for `objectives`, `None` for infeasible ones.
fn costs(raw: &[Raw], objectives: &[Objective]) -> Vec<Option<Vec<f64>>> {
    let max: Vec<f64> =
        objectives.iter().map(|&o| largest(raw.iter().filter_map(|r| r.values.map(|v| v[o])))).collect();
    raw.iter()
        .map(|r| r.values.map(|v| objectives.iter().zip(&max).map(|(&o, &m)| o.cost(v[o], m)).collect()))
        .collect()
}

/// The best grasps of one unit for objective `o` (several on ties), by position.
#[must_use]
pub fn best_of(raw: &[Raw], o: Objective) -> Vec<usize> {
    best(o, raw.iter().enumerate().filter_map(|(i, r)| r.values.map(|v| (i, v[o]))))
}

/// τ-b of objective `o` between two units over the grasps feasible in both.
fn tau(a: &[Raw], b: &[Raw], o: Objective) -> f64 {
    let (x, y): (Vec<f64>, Vec<f64>) = a
        .iter()
        .zip(b)
        .filter_map(|(p, q)| Some((p.values?[o], q.values?[o])))
        .filter(|(p, q)| !p.is_nan() && !q.is_nan())
        .unzip();
    kendall_tau_b(&x, &y)
}

/// The weighted cost of every grasp of one unit (1 for infeasible ones).
fn weighted_costs(raw: &[Raw], objectives: &[Objective], weights: &[f64]) -> Vec<f64> {
    let total: f64 = weights.iter().sum();
    costs(raw, objectives)
        .into_iter()
        .map(|c| c.map_or(1.0, |c| c.iter().zip(weights).map(|(x, w)| x * w).sum::<f64>() / total))
        .collect()
}

/// The objectives with values in this study: the paper's three, and grip with a grip model.
fn metric_objectives(grip: bool) -> Vec<Objective> {
    Objective::ALL.into_iter().filter(|o| grip || *o != Objective::Grip).collect()
}

/// The report of one task from every unit's results (in unit order).
#[must_use]
pub fn robust_report(ctx: &StudyContext, results: &[UnitResult]) -> RobustReport {
    let t = ctx.task;
    let n_grasps = ctx.grasps.len();
    let nominal = &results[0].outcomes[t];
    let samples: Vec<&[Raw]> = ctx
        .units
        .iter()
        .zip(results)
        .filter(|(u, _)| matches!(u, Unit::Sample { .. }))
        .map(|(_, r)| r.outcomes[t].as_slice())
        .collect();
    let metrics = metric_objectives(ctx.grip);
    let usable: Vec<&[Raw]> = samples.iter().copied().filter(|s| s.iter().any(|r| r.values.is_some())).collect();
    let n_usable = usable.len().max(1) as f64;
    let mut p_best = vec![BTreeMap::new(); n_grasps];
    for &o in &metrics {
        let mut share = vec![0.0; n_grasps];
        for s in &usable {
            let b = best_of(s, o);
            for &i in &b {
                share[i] += 1.0 / b.len() as f64;
            }
        }
        for (g, x) in share.iter().enumerate() {
            p_best[g].insert(o.name().to_string(), x / n_usable);
        }
    }
    let mut front = vec![0.0; n_grasps];
    let mut wcost: Vec<Vec<f64>> = vec![Vec::with_capacity(usable.len()); n_grasps];
    for s in &usable {
        let c = costs(s, ctx.objectives);
        let feasible: Vec<usize> = (0..n_grasps).filter(|&i| c[i].is_some()).collect();
        let points: Vec<Vec<f64>> = feasible.iter().filter_map(|&i| c[i].clone()).collect();
        for (k, r) in pareto_ranks(&points).iter().enumerate() {
            if *r == 0 {
                front[feasible[k]] += 1.0;
            }
        }
        for (g, w) in weighted_costs(s, ctx.objectives, ctx.weights).into_iter().enumerate() {
            wcost[g].push(w);
        }
    }
    let nominal_w = weighted_costs(nominal, ctx.objectives, ctx.weights);
    let grasps: Vec<GraspStats> = (0..n_grasps)
        .map(|g| {
            let mut by_status = BTreeMap::new();
            for s in &samples {
                if s[g].values.is_none() {
                    *by_status.entry(s[g].status.clone()).or_insert(0.0) += 1.0 / samples.len().max(1) as f64;
                }
            }
            let metric_stats = metrics
                .iter()
                .map(|&o| {
                    let x: Vec<f64> = samples.iter().filter_map(|s| s[g].values.map(|v| v[o])).collect();
                    (o.name().to_string(), Spread5::of(&x))
                })
                .collect();
            GraspStats {
                grasp: ctx.grasps[g].0,
                label: ctx.grasps[g].1.clone(),
                nominal_status: nominal[g].status.clone(),
                nominal: nominal[g]
                    .values
                    .map(|v| metrics.iter().map(|&o| (o.name().to_string(), v[o])).collect())
                    .unwrap_or_default(),
                metrics: metric_stats,
                p_infeasible: by_status.values().fold(0.0, |a, b| a + b),
                p_infeasible_by_status: by_status,
                p_best: p_best[g].clone(),
                p_front: front[g] / n_usable,
                expected_utility: 1.0 - mean_std(&wcost[g]).0,
                cvar90_cost: cvar(&wcost[g], 0.9),
            }
        })
        .collect();
    let pick = |key: &dyn Fn(&GraspStats) -> f64| -> Option<usize> {
        grasps
            .iter()
            .filter(|g| !key(g).is_nan())
            .fold(None, |b: Option<&GraspStats>, g| match b {
                Some(x) if key(x) <= key(g) => Some(x),
                _ => Some(g),
            })
            .map(|g| g.grasp)
    };
    let nominal_choice = nominal
        .iter()
        .zip(&nominal_w)
        .enumerate()
        .filter(|(_, (r, _))| r.values.is_some())
        .fold(None, |b: Option<(usize, f64)>, (i, (_, w))| match b {
            Some((_, bw)) if bw <= *w => b,
            _ => Some((i, *w)),
        })
        .map(|(i, _)| ctx.grasps[i].0);
    let rank_agreement = metrics
        .iter()
        .map(|&o| {
            let taus: Vec<f64> = samples.iter().map(|s| tau(s, nominal, o)).filter(|x| !x.is_nan()).collect();
            let a = RankAgreement {
                mean: mean_std(&taus).0,
                q05: quantile(&taus, 0.05),
                q50: quantile(&taus, 0.5),
                samples: taus.len(),
            };
            (o.name().to_string(), a)
        })
        .collect();
    let sensitivity: Vec<Sensitivity> = ctx
        .vary
        .iter()
        .enumerate()
        .map(|(e, v)| {
            let oat: Vec<&[Raw]> = ctx
                .units
                .iter()
                .zip(results)
                .filter(|(u, _)| matches!(u, Unit::OneAtATime { entry, .. } if *entry == e))
                .map(|(_, r)| r.outcomes[t].as_slice())
                .collect();
            let ranking_change = metrics
                .iter()
                .map(|&o| {
                    let d: Vec<f64> = oat
                        .iter()
                        .map(|s| tau(s, nominal, o))
                        .filter(|x| !x.is_nan())
                        .map(|x| (1.0 - x) / 2.0)
                        .collect();
                    (o.name().to_string(), mean_std(&d).0)
                })
                .collect();
            Sensitivity { key: v.key.name().to_string(), ranking_change }
        })
        .collect();
    let most_sensitive_key = metrics
        .iter()
        .filter_map(|&o| {
            let n = o.name();
            sensitivity
                .iter()
                .filter(|s| !s.ranking_change[n].is_nan())
                .fold(None, |b: Option<&Sensitivity>, s| match b {
                    Some(x) if x.ranking_change[n] >= s.ranking_change[n] => Some(x),
                    _ => Some(s),
                })
                .map(|s| (n.to_string(), s.key.clone()))
        })
        .collect();
    RobustReport {
        task: ctx.task_name.to_string(),
        grasp_set: ctx.grasp_set.to_string(),
        samples: ctx.samples,
        seed: ctx.seed,
        design: "scrambled Sobol (Owen scrambling by hashing, Burley 2020; sobol_burley 0.5)".into(),
        vary: ctx.vary_text.to_string(),
        feasibility: ctx.feasibility,
        objectives: ctx.objectives.to_vec(),
        weights: ctx.weights.to_vec(),
        p_no_feasible: (samples.len() - usable.len()) as f64 / samples.len().max(1) as f64,
        nominal_choice,
        robust_choice_expected_utility: pick(&|g| -g.expected_utility),
        robust_choice_cvar90: pick(&|g| g.cvar90_cost),
        rank_agreement,
        sensitivity,
        most_sensitive_key,
        grasps,
    }
}

/// Evaluate the units `selected` (indices into `units`) on every task and
/// grasp, in parallel over (unit, task, grasp); results in `selected`'s order.
/// `progress` is called once per finished (unit, task, grasp).
pub fn evaluate_units(
    base: &crate::pipeline::Setup,
    tasks: &[crate::planning::Task],
    grasps: &[crate::planning::Grasp],
    units: &[Unit],
    selected: &[usize],
    feasibility: Feasibility,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<UnitResult>, crate::error::Error> {
    use rayon::prelude::*;
    if feasibility == Feasibility::Filter {
        base.scene.require_gripper(crate::pipeline::comparison::FILTER_NEEDS)?;
    }
    // The variants move, weigh and time the object; its shape stays: one set of shape queries.
    let nominal = crate::pipeline::feasibility::TableClearance::new(base);
    let worlds: Vec<_> = selected
        .iter()
        .map(|&u| {
            let (s, t) = base.varied(&units[u].variant(), tasks);
            let g = nominal.sharing_object(&s);
            (s, t, g)
        })
        .collect();
    let (nt, ng) = (tasks.len(), grasps.len());
    let flat: Vec<Raw> = (0..selected.len() * nt * ng)
        .into_par_iter()
        .map(|k| -> Result<Raw, crate::error::Error> {
            let (u, t, g) = (k / (nt * ng), (k / ng) % nt, k % ng);
            let (setup, tasks, geometry) = &worlds[u];
            let raw = raw_outcome(setup, geometry, &tasks[t], &grasps[g], feasibility)?;
            progress();
            Ok(raw)
        })
        .collect::<Result<_, _>>()?;
    let mut it = flat.into_iter();
    Ok(selected
        .iter()
        .map(|&index| UnitResult { index, outcomes: (0..nt).map(|_| it.by_ref().take(ng).collect()).collect() })
        .collect())
}

fn raw_outcome(
    setup: &crate::pipeline::Setup,
    geometry: &crate::pipeline::feasibility::TableClearance,
    task: &crate::planning::Task,
    grasp: &crate::planning::Grasp,
    feasibility: Feasibility,
) -> Result<Raw, crate::error::Error> {
    if crate::pipeline::interrupt::requested() {
        return Err(crate::error::Error::Interrupted);
    }
    let values = |m: &crate::pipeline::RunMetrics| m.values(crate::metrics::objective::Norm::Integral);
    Ok(match feasibility {
        Feasibility::Filter => {
            let o = crate::pipeline::feasibility::evaluate_candidate(setup, geometry, task, grasp)?;
            match (&o.rejection, &o.metrics) {
                (None, Some(m)) => Raw { status: "ok".into(), values: Some(values(m)) },
                (Some(r), _) => Raw { status: r.label().into(), values: None },
                (None, None) => Raw { status: "no_metrics".into(), values: None },
            }
        }
        Feasibility::Pipeline => {
            let r = crate::pipeline::run::evaluate_run_with(setup, task, grasp, crate::pipeline::run::Detail::Summary)?;
            match (&r.status, &r.metrics) {
                (crate::pipeline::RunStatus::Ok, Some(m)) => Raw { status: "ok".into(), values: Some(values(m)) },
                (s, _) => Raw { status: s.label().into(), values: None },
            }
        }
    })
}
