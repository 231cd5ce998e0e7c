//! Grasp candidates evaluated per second (issue 6's target: ≥ 1000/s on this
//! 2-core machine): a candidate's whole path, i.e. the geometry checks,
//! pre-grasp IK, the descent (75 waypoints), the task-1 path (301 waypoints,
//! redundancy flow and metric bundle with the object as payload) and the
//! feasibility checks along both. The 92 top-face candidates of the dense set,
//! in parallel with rayon over all cores, with each integrator.
//!
//!     cargo bench --bench candidates

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use postgrasp::kinematics::ik::Integrator;
use postgrasp::pipeline::feasibility::{evaluate_candidate, TableClearance};
use postgrasp::pipeline::Setup;
use postgrasp::planning::{Scene, Task};
use rayon::prelude::*;

fn bench(c: &mut Criterion) {
    let scene = Scene::from_toml(postgrasp::planning::defaults::PAPER_SCENE, "paper", None).unwrap();
    let mut setup = Setup::new(scene, None).unwrap();
    let (name, text) = postgrasp::planning::defaults::PAPER_TASKS[0];
    let task = Task::from_toml(text, name, "task1").unwrap();
    let grasps: Vec<_> =
        setup.scene.dense_grasps().into_iter().filter(|g| g.label.starts_with("top close-x")).collect();
    assert_eq!(grasps.len(), 92);
    let mut g = c.benchmark_group("candidates");
    g.sample_size(20);
    g.throughput(Throughput::Elements(grasps.len() as u64));
    for integrator in [Integrator::Rk4, Integrator::Taylor] {
        setup.scene.ik.integrator = integrator;
        let geometry = TableClearance::new(&setup);
        g.bench_function(format!("{integrator:?}").to_lowercase(), |b| {
            b.iter(|| {
                let n: usize = grasps
                    .par_iter()
                    .map(|gr| {
                        usize::from(evaluate_candidate(&setup, &geometry, &task, gr).unwrap().rejection.is_none())
                    })
                    .sum();
                black_box(n)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
