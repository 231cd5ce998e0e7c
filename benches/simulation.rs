//! Simulation cost. The peer, MuJoCo's C loop with the same computed-torque
//! control on the same arm and box, is measured beside the step benchmark by
//! `tools/peer_bench/run.sh` (one core, one run; ratios in docs/benchmarks.md);
//! `tools/peer_bench/profile_step.sh` shows where the step's time goes.
//!
//! The friction grasp's cost per step against the fixed grasp: the two
//! `run_task1_g5_*` benchmarks (same run, 12 301 steps each) less
//! `references_task1_g5` (the planning both do first), per step.
//!
//!     cargo bench --bench simulation

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use postgrasp::control::ComputedTorque;
use postgrasp::engine::{SimWorld, WorldOptions};
use postgrasp::model::Payload;
use postgrasp::pipeline::{evaluate_run, Setup};
use postgrasp::planning::{Scene, Task};
use postgrasp::sim::references::references;
use postgrasp::sim::{simulate_run, SimOptions};
use postgrasp::Data;
use rayon::prelude::*;

fn setup() -> Setup {
    let scene = Scene::from_toml(postgrasp::planning::defaults::PAPER_SCENE, "paper", None).unwrap();
    Setup::new(scene, None).unwrap()
}

fn bench(c: &mut Criterion) {
    let s = setup();
    let o = &s.scene.object;
    let props = postgrasp::sim::scene_props(&s, None);
    // The arm holding the object in the air, under computed torque towards a fixed posture.
    let q0 = s.q_start.clone();
    let mut sim = SimWorld::new(&s.chain, Some(&props), &q0, WorldOptions::default());
    let wrist = s.chain.nv() - 1;
    let offset = sim.attach_object(wrist).unwrap();
    let body_from_frame = s.chain.frames[s.frame].body_from_frame;
    let payload = Payload {
        frame: s.scene.tool_frame.clone(),
        frame_from_com: body_from_frame.inverse() * offset,
        mass: o.mass,
        inertia_com: o.inertia_com,
    };
    let model = s.chain.with_payload(&payload).unwrap();
    let mut data = Data::new(&model);
    let ctrl = ComputedTorque { kp: 400.0, kd: 40.0 };
    let zeros = vec![0.0; 7];
    let mut g = c.benchmark_group("simulation");
    g.bench_function("step_with_computed_torque_arm_and_object", |b| {
        b.iter(|| {
            let (q, v) = sim.state();
            let cmd = ctrl.command(&model, &mut data, (&q, &v), (&q0, &zeros, &zeros));
            sim.set_torques(&cmd.tau);
            sim.step();
            black_box(cmd.tau[0])
        })
    });
    let tasks: Vec<Task> =
        postgrasp::planning::defaults::PAPER_TASKS.iter().map(|(n, t)| Task::from_toml(t, n, n).unwrap()).collect();
    let pairs: Vec<(usize, usize)> = (0..3).flat_map(|t| (0..10).map(move |g| (t, g))).collect();
    g.sample_size(10);
    g.bench_function("paper_sweep_3x10_analytic_and_simulated", |b| {
        b.iter(|| {
            let n: usize = pairs
                .par_iter()
                .map(|&(t, gi)| {
                    let grasp = &s.scene.grasps[gi];
                    let a = evaluate_run(&s, &tasks[t], grasp).unwrap();
                    let r = simulate_run(&s, &tasks[t], grasp, &SimOptions::default()).unwrap();
                    a.waypoints.len() + r.log.len()
                })
                .sum();
            black_box(n)
        })
    });
    // One whole run (task 1, grasp 5, 12 301 steps) with the object fixed to the
    // hand and held by friction (scenes/paper_friction.toml): the cost per step of
    // the friction grasp against the weld is the ratio of the two.
    let friction =
        Setup::new(Scene::from_file(std::path::Path::new("scenes/paper_friction.toml")).unwrap(), None).unwrap();
    // The joint references both runs plan first (the same for both), to subtract.
    g.bench_function("references_task1_g5", |b| {
        b.iter(|| black_box(references(&s, &tasks[0], &s.scene.grasps[4], 1e-3).unwrap().steps.len()))
    });
    for (name, setup) in [("run_task1_g5_fixed_grasp", &s), ("run_task1_g5_friction_grasp", &friction)] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let r = simulate_run(setup, &tasks[0], &setup.scene.grasps[4], &SimOptions::default()).unwrap();
                black_box(r.log.len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
