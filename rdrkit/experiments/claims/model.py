"""A claim of the paper, how it is registered, and how one setting's claims are decided.

A claim is one or more ``Test``s on per-run numbers (``summary.per_run``). A claim of
``kind`` "better" or "similar" holds when its p-value, corrected with Holm's method across
every tested claim of the setting, is at most ``ALPHA``; its p-value is the largest of its
tests' (an intersection-union test: every comparison must hold), or, for a claim about "the
majority" of ``k`` of its tests, the ``k``-th smallest after Holm's correction within the
claim. A claim of kind "count" holds when every count is within its stated tolerance.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rdrkit.envs.schemas import STEP_CAPS

from .stats import (
    ALPHA,
    Test,
    above,
    below,
    count_within,
    greater,
    less,
    max_below,
    near,
    paired_less,
    similar,
)

__all__ = ["BETTER", "COUNT", "SIMILAR", "Claim", "ClaimSpec", "Runs", "REGISTRY", "claim", "decide"]

BETTER, SIMILAR, COUNT = "better", "similar", "count"
_MEASURE = {
    "steps": "steps, all episodes",
    "steps_early": "steps, first fifth",
    "steps_first_tenth": "steps, first tenth",
    "steps_late": "steps, last tenth",
    "reward": "reward, all episodes",
    "total_steps": "steps per run",
    "max_steps": "longest episode",
    "interactions": "interactions per run",
    "interaction_pct": "interaction %",
    "advice_first_tenth": "share of interactions in the first tenth",
    "converged_episode": "convergence episode",
}


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims decided on these results: where it is made, the tests, the verdict."""

    id: str
    text: str
    where: str
    kind: str
    threshold: str
    holds: bool
    verdict: str  # "holds", "does not hold", "matched by construction"
    estimate: float  # of the deciding test (the one with the largest p-value, or the worst count)
    ci95: tuple[float, float]
    p_value: float | None
    p_holm: float | None
    tests: tuple[Test, ...] = ()
    majority: int = 0

    def deciding(self) -> Test:
        """The comparison the verdict turns on (the claim's estimate, interval and p-value are its)."""
        return _deciding(self.tests, self.kind, self.majority)

    def detail(self) -> str:
        """The deciding comparison, its estimate, interval and p-value, and the rule, on one line."""
        numbers = (
            f"{self.deciding().label}: {_show(self.estimate)} [{_show(self.ci95[0])}, {_show(self.ci95[1])}]"
        )
        if self.p_value is not None:
            numbers += f", p = {_p(self.p_value)}, Holm {_p(self.p_holm)}"
        return f"{numbers}; {self.threshold}"

    def record(self) -> dict[str, Any]:
        """What sweep.json keeps of a claim."""
        return {
            "id": self.id,
            "holds": self.holds,
            "verdict": self.verdict,
            "estimate": self.estimate,
            "ci95": list(self.ci95),
            "p_value": self.p_value,
            "p_holm": self.p_holm,
            "threshold": self.threshold,
        }


def _show(value: float) -> str:
    return f"{value:.3g}" if abs(value) < 10 else f"{value:.1f}"


def _p(value: float | None) -> str:
    if value is None:
        return "-"
    return "<0.0001" if value < 1e-4 else f"{value:.4f}"


def _deciding(tests: tuple[Test, ...], kind: str, majority: int = 0) -> Test:
    """The test the verdict turns on: the first failing count, the k-th smallest p, or the largest."""
    if kind == COUNT:
        failing = [t for t in tests if not t.passed]
        return failing[0] if failing else tests[0]
    ordered = sorted(tests, key=lambda t: t.p_value if t.p_value is not None else 1.0)
    return ordered[majority - 1] if majority else ordered[-1]


class Runs:
    """The per-run numbers of a setting's experiments, and the tests named by experiment."""

    def __init__(self, entries: dict[str, dict[str, Any]]) -> None:
        self.entries = entries

    def __call__(self, name: str, measure: str) -> Any:
        import numpy as np

        return np.asarray(self.entries[name]["per_run"][measure], dtype=float)

    def cap(self, name: str) -> int:
        """The step cap of an experiment's episodes."""
        e = self.entries[name]
        return int(e["spec"].get("max_steps") or STEP_CAPS.get(e["env"], 1000))

    def less(self, a: str, b: str, measure: str, factor: float = 1.0) -> Test:
        scaled = f"{factor:g} x " if factor != 1.0 else ""
        label = f"{a} < {scaled}{b} ({_MEASURE[measure]})"
        return less(self(a, measure), self(b, measure), label, factor)

    def greater(self, a: str, b: str, measure: str) -> Test:
        return greater(self(a, measure), self(b, measure), f"{a} > {b} ({_MEASURE[measure]})")

    def similar(self, a: str, b: str, measure: str) -> Test:
        return similar(self(a, measure), self(b, measure), f"{a} ~ {b} ({_MEASURE[measure]})")

    def paired_less(self, name: str, a: str, b: str, factor: float = 1.0) -> Test:
        scaled = f"{factor:g} x " if factor != 1.0 else ""
        label = f"{name}: {_MEASURE[a]} < {scaled}{_MEASURE[b]}"
        return paired_less(self(name, a), self(name, b), label, factor)

    def below(self, name: str, measure: str, bound: float) -> Test:
        return below(self(name, measure), bound, f"{name} < {bound:g} ({_MEASURE[measure]})")

    def above(self, name: str, measure: str, bound: float) -> Test:
        return above(self(name, measure), bound, f"{name} > {bound:g} ({_MEASURE[measure]})")

    def near(self, name: str, measure: str, target: float) -> Test:
        return near(self(name, measure), target, f"{name} ~ {target:g} ({_MEASURE[measure]})")

    def count_within(self, name: str, measure: str, target: float, tolerance: float) -> Test:
        label = f"{name} = {target:g} +- {tolerance:g} ({_MEASURE[measure]})"
        return count_within(self(name, measure), target, tolerance, label)

    def max_below(self, name: str, measure: str, bound: float) -> Test:
        label = f"{name}: share of runs reaching {bound:g} ({_MEASURE[measure]})"
        return max_below(self(name, measure), bound, label)


@dataclass(frozen=True)
class ClaimSpec:
    """A claim as registered: its words, its source in the paper, its threshold and its tests."""

    id: str
    needs: tuple[str, ...]
    text: str
    where: str
    kind: str
    threshold: str
    tests: Callable[[Runs], list[Test]]
    majority: int = 0  # > 0: holds when this many of its tests do (after Holm within the claim)
    construction: bool = False  # matched by construction: reported, never counted


#: Every claim, in the order it is registered (the paper's order, section by section).
REGISTRY: list[ClaimSpec] = []


def claim(
    claim_id: str,
    *needs: str,
    text: str,
    where: str,
    kind: str,
    threshold: str,
    majority: int = 0,
    construction: bool = False,
) -> Callable[[Callable[[Runs], list[Test]]], Callable[[Runs], list[Test]]]:
    """Register the decorated function as the tests of a claim needing experiments ``needs``."""

    def register(tests: Callable[[Runs], list[Test]]) -> Callable[[Runs], list[Test]]:
        if any(c.id == claim_id for c in REGISTRY):
            raise AssertionError(f"claim {claim_id} is registered twice")
        REGISTRY.append(
            ClaimSpec(claim_id, needs, text, where, kind, threshold, tests, majority, construction)
        )
        return tests

    return register


def _claim_p(spec: ClaimSpec, tests: list[Test]) -> float:
    from .stats import holm

    ps = [t.p_value if t.p_value is not None else 1.0 for t in tests]
    if spec.majority:
        return sorted(holm(ps))[spec.majority - 1]
    return max(ps)


def decide(specs: list[ClaimSpec], entries: dict[str, dict[str, Any]]) -> list[Claim]:
    """The claims of ``specs`` whose experiments are all in ``entries``, decided together."""
    from .stats import holm

    runs = Runs(entries)
    done = [(s, s.tests(runs)) for s in specs if all(n in entries for n in s.needs)]
    tested = [i for i, (s, _) in enumerate(done) if s.kind != COUNT and not s.construction]
    adjusted = dict(zip(tested, holm([_claim_p(*done[i]) for i in tested]), strict=True))
    out = []
    for i, (spec, tests) in enumerate(done):
        deciding = _deciding(tuple(tests), spec.kind, spec.majority)
        p = _claim_p(spec, tests) if spec.kind != COUNT else None
        p_holm = adjusted.get(i)
        if spec.kind == COUNT:
            holds = all(t.passed for t in tests)
        else:
            holds = (p_holm if p_holm is not None else 1.0) <= ALPHA
        verdict = "matched by construction" if spec.construction else ("holds" if holds else "does not hold")
        out.append(
            Claim(
                spec.id,
                spec.text,
                spec.where,
                spec.kind,
                spec.threshold,
                holds,
                verdict,
                round(deciding.estimate, 4),
                (round(deciding.ci95[0], 4), round(deciding.ci95[1], 4)),
                None if p is None else float(f"{p:.6g}"),
                None if p_holm is None else float(f"{p_holm:.6g}"),
                tuple(_rounded(t) for t in tests),
                spec.majority,
            )
        )
    return out


def _rounded(t: Test) -> Test:
    p = None if t.p_value is None else float(f"{t.p_value:.6g}")
    return Test(
        t.label, t.method, round(t.estimate, 4), (round(t.ci95[0], 4), round(t.ci95[1], 4)), p, t.passed
    )
