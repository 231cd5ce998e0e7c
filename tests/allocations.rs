//! "No allocation per waypoint in the hot loop" (issue 6), measured: a counting
//! global allocator (this test binary only) sees the same number of heap
//! allocations for a candidate's whole evaluation whether the task path has
//! 301 or 1201 waypoints, with either integrator.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::repo;
use postgrasp::kinematics::ik::Integrator;
use postgrasp::pipeline::feasibility::{evaluate_candidate, TableClearance};
use postgrasp::planning::Task;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn allocations_do_not_grow_with_the_number_of_waypoints() {
    let mut setup = common::paper_setup(None);
    let text = std::fs::read_to_string(repo("tasks/task1.toml")).unwrap();
    let coarse = Task::from_toml(&text, "task1", "task1").unwrap();
    let fine = Task::from_toml(&text.replace("sample_rate = 50.0", "sample_rate = 200.0"), "task1", "x4").unwrap();
    // The two tasks differ only in their sample rate: 301 and 1201 waypoints (else the comparison is vacuous).
    assert_eq!((coarse.sample_rate, fine.sample_rate), (50.0, 200.0));
    assert_eq!(coarse.segments, fine.segments);
    let grasp = setup.scene.grasps[4].clone();
    for integrator in [Integrator::Taylor, Integrator::Rk4] {
        setup.scene.ik.integrator = integrator;
        let geometry = TableClearance::new(&setup);
        let count = |task: &Task| {
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            let out = evaluate_candidate(&setup, &geometry, task, &grasp).unwrap();
            assert!(out.rejection.is_none(), "{:?}", out.rejection);
            ALLOCATIONS.load(Ordering::Relaxed) - before
        };
        let (a, b) = (count(&coarse), count(&fine));
        eprintln!("{integrator:?}: {a} allocations at 301 waypoints, {b} at 1201");
        assert_eq!(a, b, "{integrator:?}: allocations grow with the waypoints ({a} vs {b})");
    }
}
