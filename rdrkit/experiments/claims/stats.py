"""The statistical tests that decide the paper's claims, on one number per run.

Every test is a library's (scipy.stats, statsmodels), wrapped so that each returns a ``Test``:
what was compared, the estimate with its two-sided 95% interval, and the test's p-value.

- ``less``/``greater``: a one-sided Welch t-test of mean(a) against ``factor`` x mean(b)
  (``factor`` 0.9 is "at least 10% lower", 1.1 "not more than 10% higher");
- ``paired_less``: a one-sided paired t-test of two measures of the same runs;
- ``similar``: two one-sided Welch tests (TOST) that mean(a) - mean(b) lies within
  ``MARGIN`` (10%) of mean(b), the reference, whose mean is taken as the margin's scale;
- ``below``/``above``/``near``: the same against a fixed number (one-sample t-test, TOST);
- ``count_within``/``max_below``: no test: a count compared with its stated tolerance (for
  ``max_below``, the share of runs that reach the bound, which must be 0).

Samples with no spread at all (every run the same number, as a rule user's interaction
count) have no t statistic; they are decided exactly: p = 0 where the inequality holds, 1
where it does not.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

__all__ = [
    "ALPHA",
    "MARGIN",
    "Test",
    "above",
    "below",
    "count_within",
    "greater",
    "holm",
    "less",
    "max_below",
    "near",
    "paired_less",
    "preload",
    "similar",
]


ALPHA = 0.05  # every test's level, after Holm's correction across the claims of one setting
MARGIN = 0.10  # "similar", "the same", "no significant difference": within 10% of the reference


def preload() -> None:
    """Import the libraries the tests use (SciPy's import alone is over a second), ahead of
    the first test: ``rdrkit.experiments.pipeline`` does it beside the workers."""
    import numpy  # noqa: F401
    import scipy.stats  # noqa: F401
    import statsmodels.stats.multitest
    import statsmodels.stats.proportion
    import statsmodels.stats.weightstats  # noqa: F401


@dataclass(frozen=True)
class Test:
    """One comparison of a claim: its estimate, the estimate's 95% interval, the p-value."""

    label: str
    method: str
    estimate: float
    ci95: tuple[float, float]
    p_value: float | None  # None: a count compared with its tolerance
    passed: bool  # p_value <= ALPHA (before any correction), or the count within its tolerance


def _array(values: Any) -> Any:
    import numpy as np

    return np.asarray(values, dtype=float)


def _finish(label: str, method: str, estimate: float, ci: Any, p: float) -> Test:
    if not math.isfinite(p):  # one run only: no test is possible, so nothing is shown
        p = 1.0
    low, high = (float(v) for v in ci)
    if not (math.isfinite(low) and math.isfinite(high)):
        low = high = float(estimate)
    return Test(label, method, float(estimate), (low, high), float(p), bool(p <= ALPHA))


def _flat(*samples: Any) -> bool:
    return all(float(s.std()) == 0.0 for s in samples)


def _welch(a: Any, b: Any, alternative: str) -> tuple[float, Any]:
    from scipy import stats

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # one flat sample: scipy warns, the test stands
        one = stats.ttest_ind(a, b, equal_var=False, alternative=alternative)
        both = stats.ttest_ind(a, b, equal_var=False)
    return float(one.pvalue), both.confidence_interval(0.95)


def less(a: Any, b: Any, label: str, factor: float = 1.0) -> Test:
    """H1: mean(a) < factor x mean(b) (one-sided Welch); the estimate is the difference."""
    a, b = _array(a), factor * _array(b)
    estimate = float(a.mean() - b.mean())
    if _flat(a, b):
        return _finish(
            label, "exact (no spread)", estimate, (estimate, estimate), 0.0 if estimate < 0 else 1.0
        )
    p, ci = _welch(a, b, "less")
    return _finish(label, "one-sided Welch t-test", estimate, ci, p)


def greater(a: Any, b: Any, label: str, factor: float = 1.0) -> Test:
    """H1: mean(a) > factor x mean(b) (one-sided Welch)."""
    a, b = _array(a), factor * _array(b)
    estimate = float(a.mean() - b.mean())
    if _flat(a, b):
        return _finish(
            label, "exact (no spread)", estimate, (estimate, estimate), 0.0 if estimate > 0 else 1.0
        )
    p, ci = _welch(a, b, "greater")
    return _finish(label, "one-sided Welch t-test", estimate, ci, p)


def paired_less(a: Any, b: Any, label: str, factor: float = 1.0) -> Test:
    """H1: mean(a - factor x b) < 0 over the same runs (one-sided paired t-test)."""
    from scipy import stats

    diff = _array(a) - factor * _array(b)
    estimate = float(diff.mean())
    if _flat(diff):
        return _finish(
            label, "exact (no spread)", estimate, (estimate, estimate), 0.0 if estimate < 0 else 1.0
        )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        result = stats.ttest_1samp(diff, 0.0, alternative="less")
        ci = stats.ttest_1samp(diff, 0.0).confidence_interval(0.95)
    return _finish(label, "one-sided paired t-test", estimate, ci, float(result.pvalue))


def _one_sample(a: Any, bound: float, label: str, alternative: str) -> Test:
    from scipy import stats

    a = _array(a)
    estimate = float(a.mean() - bound)
    if _flat(a):
        holds = estimate < 0 if alternative == "less" else estimate > 0
        return _finish(label, "exact (no spread)", estimate, (estimate, estimate), 0.0 if holds else 1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        p = float(stats.ttest_1samp(a, bound, alternative=alternative).pvalue)
        ci = stats.ttest_1samp(a, bound).confidence_interval(0.95)  # of the mean: shifted below
    return _finish(label, "one-sided one-sample t-test", estimate, (ci[0] - bound, ci[1] - bound), p)


def below(a: Any, bound: float, label: str) -> Test:
    """H1: mean(a) < bound; the estimate is mean(a) - bound."""
    return _one_sample(a, bound, label, "less")


def above(a: Any, bound: float, label: str) -> Test:
    """H1: mean(a) > bound; the estimate is mean(a) - bound."""
    return _one_sample(a, bound, label, "greater")


def similar(a: Any, b: Any, label: str, margin: float = MARGIN) -> Test:
    """H1: |mean(a) - mean(b)| < margin x |mean(b)| (TOST, two one-sided Welch tests)."""
    from statsmodels.stats.weightstats import ttost_ind

    a, b = _array(a), _array(b)
    delta = margin * abs(float(b.mean()))
    estimate = float(a.mean() - b.mean())
    method = f"TOST (Welch), margin +-{delta:.4g}"
    if _flat(a, b):
        return _finish(label, method, estimate, (estimate, estimate), 0.0 if abs(estimate) < delta else 1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        p = float(ttost_ind(a, b, -delta, delta, usevar="unequal")[0])
        _, ci = _welch(a, b, "two-sided")
    return _finish(label, method, estimate, ci, p)


def near(a: Any, target: float, label: str, margin: float = MARGIN) -> Test:
    """H1: |mean(a) - target| < margin x |target| (one-sample TOST)."""
    from scipy import stats
    from statsmodels.stats.weightstats import DescrStatsW

    a = _array(a)
    delta = margin * abs(target)
    estimate = float(a.mean() - target)
    method = f"TOST (one sample), margin +-{delta:.4g}"
    if _flat(a):
        return _finish(label, method, estimate, (estimate, estimate), 0.0 if abs(estimate) < delta else 1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        p = float(DescrStatsW(a).ttost_mean(target - delta, target + delta)[0])
        ci = stats.ttest_1samp(a, target).confidence_interval(0.95)  # of the mean: shifted below
    return _finish(label, method, estimate, (ci[0] - target, ci[1] - target), p)


def _interval(a: Any) -> tuple[float, float]:
    from scipy import stats

    if a.size < 2 or _flat(a):
        return float(a.mean()), float(a.mean())
    ci = stats.ttest_1samp(a, 0.0).confidence_interval(0.95)
    return float(ci[0]), float(ci[1])


def count_within(a: Any, target: float, tolerance: float, label: str) -> Test:
    """The mean of a count within ``tolerance`` of ``target``; the estimate is the mean itself."""
    a = _array(a)
    estimate = float(a.mean())
    return Test(
        label,
        f"count, tolerance +-{tolerance:g}",
        estimate,
        _interval(a),
        None,
        abs(estimate - target) <= tolerance,
    )


def max_below(a: Any, bound: float, label: str) -> Test:
    """No value reaches ``bound`` ("never reaches"): the estimate is the share of runs that do, with
    its Wilson 95% interval; it holds only at 0."""
    from statsmodels.stats.proportion import proportion_confint

    a = _array(a)
    reached = int((a >= bound).sum())
    low, high = proportion_confint(reached, a.size, alpha=0.05, method="wilson")
    method = "count: share of runs reaching the bound"
    return Test(label, method, reached / a.size, (float(low), float(high)), None, reached == 0)


def holm(p_values: list[float]) -> list[float]:
    """Holm's step-down adjustment of ``p_values`` (statsmodels), in the same order."""
    if not p_values:
        return []
    from statsmodels.stats.multitest import multipletests

    return [float(p) for p in multipletests(p_values, alpha=ALPHA, method="holm")[1]]
