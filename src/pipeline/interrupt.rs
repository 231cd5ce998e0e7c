//! Cooperative interruption (Ctrl-C, SIGTERM): the CLI sets the flag, long
//! loops poll it and stop at a point where nothing is half-written.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Ask running sweeps to stop.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Clear a stop request (an embedding, such as the Python bindings, that goes
/// on after an interrupted call; the CLI exits instead).
pub fn reset() {
    REQUESTED.store(false, Ordering::SeqCst);
}

/// Has a stop been asked for?
#[must_use]
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// The environment variable that names a [`test_point`].
pub const TEST_POINT_VAR: &str = "POSTGRASP_TEST_INTERRUPT";

/// A place where a signal's timing matters: `runs_done` (all runs finished,
/// nothing yet written), `mid_simulation` (a simulated run's middle step). When
/// `POSTGRASP_TEST_INTERRUPT` names it, a stop is requested here as if Ctrl-C
/// had arrived at that instant: the tests use it to check that a late signal
/// leaves files and exit code in agreement, and that a run stops at its next
/// check, which a real signal cannot hit reliably. Without the variable it does nothing.
pub fn test_point(name: &str) {
    if std::env::var_os(TEST_POINT_VAR).is_some_and(|v| v == name) {
        request();
    }
}
