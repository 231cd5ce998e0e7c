#!/usr/bin/env python3
"""Golden values for postgrasp's sample statistics (src/metrics/stats.rs), from
NumPy and SciPy: quantiles by numpy.quantile (method 'linear', Hyndman-Fan type 7),
Kendall's tau-b by scipy.stats.kendalltau (variant 'b'), the sample standard
deviation by numpy.std(ddof=1), and CVaR at 90 % as the mean of the worst tail
computed by integrating the empirical quantile function with fractions.Fraction
(exact rationals). Run once; the output is committed as tests/fixtures/stats_golden.json:

    pip install numpy scipy && python3 tools/stats_golden.py > tests/fixtures/stats_golden.json
"""
import json
from fractions import Fraction

import numpy as np
import scipy
from scipy.stats import kendalltau

rng = np.random.default_rng(20261215)
cases = []
for n in [1, 2, 3, 7, 10, 15, 20, 33, 100]:
    x = rng.normal(size=n).round(3)
    # Coarse copies make ties.
    y = (x + rng.normal(scale=0.7, size=n)).round(0)
    case = {"x": x.tolist(), "y": y.tolist()}
    case["quantiles"] = {str(p): float(np.quantile(x, p)) for p in [0.0, 0.05, 0.25, 0.5, 0.95, 1.0]}
    case["mean"] = float(np.mean(x))
    case["std"] = float(np.std(x, ddof=1)) if n > 1 else None
    if n > 1 and len(set(x)) > 1 and len(set(y)) > 1:
        case["kendall_tau_b"] = float(kendalltau(x, y, variant="b").statistic)
    # CVaR_0.9 = 10 * integral over u in (0.9, 1] of the step quantile x_(ceil(u n)).
    s = sorted(Fraction(str(v)) for v in x)
    alpha = Fraction(9, 10)
    total = sum(v * max(Fraction(0), Fraction(i + 1, n) - max(Fraction(i, n), alpha)) for i, v in enumerate(s))
    case["cvar90"] = float(total / (1 - alpha))
    cases.append(case)

# Kendall's tau-b on data tied in both samples at once (pairs (i, j) with
# x_i = x_j and y_i = y_j), which tau-b's denominator counts in both tie terms:
# both samples coarse, so joint ties are many; the count of such pairs is
# recorded so a test can see the case holds some.
rng_joint = np.random.default_rng(20261217)
joint = []
for n in [4, 9, 16, 30, 64]:
    x = rng_joint.integers(0, 4, size=n).astype(float)
    y = (x + rng_joint.integers(-1, 2, size=n)).astype(float)
    both = sum(1 for i in range(n) for j in range(i + 1, n) if x[i] == x[j] and y[i] == y[j])
    joint.append({"x": x.tolist(), "y": y.tolist(), "pairs_tied_in_both": both,
                  "kendall_tau_b": float(kendalltau(x, y, variant="b").statistic)})
# A hand-made case: two pairs tied in both, one in x only, one in y only.
x = [1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 4.0]
y = [5.0, 5.0, 6.0, 6.0, 7.0, 8.0, 7.0]
joint.append({"x": x, "y": y, "pairs_tied_in_both": 2, "kendall_tau_b": float(kendalltau(x, y, variant="b").statistic)})
print(json.dumps({"numpy": np.__version__, "scipy": scipy.__version__, "cases": cases, "joint_tie_cases": joint},
                 indent=1))
