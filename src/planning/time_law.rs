//! Time laws `s(τ)`, τ = t/T ∈ [0, 1], for a segment of duration T.

use serde::{Deserialize, Serialize};

/// The trapezoidal law's acceleration fraction when a segment gives none.
pub const DEFAULT_ACCEL_FRACTION: f64 = 0.25;

/// How a segment's path parameter evolves in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TimeLaw {
    /// `s = 10τ³ − 15τ⁴ + 6τ⁵`: zero velocity and acceleration at both ends (Flash & Hogan 1985).
    #[default]
    MinimumJerk,
    /// `s = 3τ² − 2τ³`: zero velocity at both ends, acceleration jumps there.
    Cubic,
    /// A trapezoidal velocity profile: constant acceleration for a fraction `f`
    /// of the duration, constant speed `1/(1−f)` (in units of 1/T), constant
    /// deceleration for the last `f`. The acceleration steps (an infinite
    /// jerk) at τ = 0, f, 1−f and 1.
    Trapezoidal,
}

impl TimeLaw {
    /// Its name in task files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            TimeLaw::MinimumJerk => "minimum_jerk",
            TimeLaw::Cubic => "cubic",
            TimeLaw::Trapezoidal => "trapezoidal",
        }
    }

    /// `(s, ds/dt, d²s/dt²)` at time `t` of a segment of duration `duration` (t
    /// clamped to it), the trapezoidal law with `DEFAULT_ACCEL_FRACTION`.
    #[must_use]
    pub fn eval(self, t: f64, duration: f64) -> (f64, f64, f64) {
        self.eval_shaped(DEFAULT_ACCEL_FRACTION, t, duration)
    }

    /// [`TimeLaw::eval`] with the trapezoidal law's acceleration fraction
    /// `accel_fraction` ∈ (0, 0.5] (ignored by the other laws).
    #[must_use]
    pub fn eval_shaped(self, accel_fraction: f64, t: f64, duration: f64) -> (f64, f64, f64) {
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
            TimeLaw::Trapezoidal => {
                let f = accel_fraction;
                let peak = 1.0 / (1.0 - f);
                let acc = peak / f;
                if tau < f {
                    (0.5 * acc * tau * tau, acc * tau, acc)
                } else if tau <= 1.0 - f {
                    (peak * (tau - 0.5 * f), peak, 0.0)
                } else {
                    let r = 1.0 - tau;
                    (1.0 - 0.5 * acc * r * r, acc * r, -acc)
                }
            }
        };
        (s, ds / duration, dds / (duration * duration))
    }
}
