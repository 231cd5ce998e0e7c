//! A clamped cubic spline through samples at increasing, irregular times: C² (its
//! acceleration is continuous), at rest at both ends (`ẋ = 0` at the first
//! and last sample), exact derivatives in closed form.

/// A cubic spline of one coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Spline {
    t: Vec<f64>,
    x: Vec<f64>,
    /// Second derivative at each knot.
    m: Vec<f64>,
}

impl Spline {
    /// The spline through `(t[k], x[k])`; `t` strictly increasing, at least 2
    /// knots (the caller checks). Solves the tridiagonal system for the knots'
    /// second derivatives by the Thomas algorithm (diagonally dominant: stable).
    #[must_use]
    pub fn clamped(t: &[f64], x: &[f64]) -> Spline {
        let n = t.len();
        debug_assert!(n >= 2 && x.len() == n);
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        // Rows: end conditions ẋ(t₀) = 0 and ẋ(t_{n-1}) = 0, interior continuity of ẋ.
        let mut sub = vec![0.0; n];
        let mut diag = vec![0.0; n];
        let mut sup = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        let slope = |k: usize| (x[k + 1] - x[k]) / h[k];
        diag[0] = h[0] / 3.0;
        sup[0] = h[0] / 6.0;
        rhs[0] = slope(0);
        for k in 1..n - 1 {
            sub[k] = h[k - 1] / 6.0;
            diag[k] = (h[k - 1] + h[k]) / 3.0;
            sup[k] = h[k] / 6.0;
            rhs[k] = slope(k) - slope(k - 1);
        }
        sub[n - 1] = h[n - 2] / 6.0;
        diag[n - 1] = h[n - 2] / 3.0;
        rhs[n - 1] = -slope(n - 2);
        for k in 1..n {
            let w = sub[k] / diag[k - 1];
            diag[k] -= w * sup[k - 1];
            rhs[k] -= w * rhs[k - 1];
        }
        let mut m = vec![0.0; n];
        m[n - 1] = rhs[n - 1] / diag[n - 1];
        for k in (0..n - 1).rev() {
            m[k] = (rhs[k] - sup[k] * m[k + 1]) / diag[k];
        }
        Spline { t: t.to_vec(), x: x.to_vec(), m }
    }

    /// The interval `[t_k, t_{k+1}]` holding `t` (clamped to the knots), by bisection.
    fn interval(&self, t: f64) -> usize {
        let n = self.t.len();
        match self.t.binary_search_by(|k| k.total_cmp(&t)) {
            Ok(k) => k.min(n - 2),
            Err(k) => k.saturating_sub(1).min(n - 2),
        }
    }

    /// `(x, ẋ, ẍ)` at `t` (clamped to the first and last knot).
    #[must_use]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let t = t.clamp(self.t[0], self.t[self.t.len() - 1]);
        let k = self.interval(t);
        let h = self.t[k + 1] - self.t[k];
        let (a, b) = ((self.t[k + 1] - t) / h, (t - self.t[k]) / h);
        let (m0, m1) = (self.m[k], self.m[k + 1]);
        let (x0, x1) = (self.x[k], self.x[k + 1]);
        let x = a * x0 + b * x1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let dx = (x1 - x0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        let ddx = a * m0 + b * m1;
        (x, dx, ddx)
    }
}
