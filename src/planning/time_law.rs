//! Time laws `s(τ)`, τ = t/T ∈ [0, 1], for a segment of duration T.

use serde::{Deserialize, Serialize};

/// How a segment's path parameter evolves in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TimeLaw {
    /// `s = 10τ³ − 15τ⁴ + 6τ⁵`: zero velocity and acceleration at both ends (Flash & Hogan 1985).
    #[default]
    MinimumJerk,
    /// `s = 3τ² − 2τ³`: zero velocity at both ends, acceleration jumps there.
    Cubic,
}

impl TimeLaw {
    /// `(s, ds/dt, d²s/dt²)` at time `t` of a segment of duration `duration` (t clamped to it).
    #[must_use]
    pub fn eval(self, t: f64, duration: f64) -> (f64, f64, f64) {
        let tau = (t / duration).clamp(0.0, 1.0);
        let (s, ds, dds) = match self {
            TimeLaw::MinimumJerk => {
                let (t2, t3) = (tau * tau, tau * tau * tau);
                (
                    t3 * (10.0 - 15.0 * tau + 6.0 * t2),
                    30.0 * t2 * (1.0 - tau) * (1.0 - tau),
                    60.0 * tau - 180.0 * t2 + 120.0 * t3,
                )
            }
            TimeLaw::Cubic => (tau * tau * (3.0 - 2.0 * tau), 6.0 * tau * (1.0 - tau), 6.0 - 12.0 * tau),
        };
        (s, ds / duration, dds / (duration * duration))
    }
}
