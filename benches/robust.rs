//! `postgrasp robust` at the size the issue names: the paper's 10 grasps x 3
//! tasks x 256 samples (plus the nominal scene and 4 one-at-a-time variants per
//! key), screening integrator, rayon over samples x grasps. Target: under a
//! minute on 2 cores.
//!
//!     cargo bench --bench robust

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use postgrasp::metrics::objective::Objective;
use postgrasp::pipeline::robust::Feasibility;
use postgrasp::study::{RobustRequest, Robustness, RunSet, Study};

fn bench(c: &mut Criterion) {
    let request = RobustRequest {
        runs: RunSet { grasps: "paper".into(), ..RunSet::default() },
        samples: 256,
        seed: 1,
        vary: "object.position=0.02,object.yaw_deg=5,object.mass=0.2,task.duration=0.2".into(),
        objectives: Objective::PAPER.to_vec(),
        weights: None,
        feasibility: Feasibility::Filter,
        integrator: None,
        claims: None,
    };
    let study = Robustness::prepare(&request).unwrap();
    let all: Vec<usize> = (0..study.units().len()).collect();
    let mut g = c.benchmark_group("robust");
    g.sample_size(10);
    g.bench_function("paper_10_grasps_3_tasks_256_samples", |b| {
        b.iter(|| {
            // The units write nothing: the output folder is not used.
            let r = study.evaluate(&all, std::path::Path::new("."), &|| {}).unwrap();
            black_box(r.len())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
