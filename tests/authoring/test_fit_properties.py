"""fit on random consistent labellings: every case ends right and every cornerstone holds."""

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from rdrkit.authoring.cases import LabelledCase
from rdrkit.authoring.expert import AutoExpert
from rdrkit.authoring.fit import fit
from rdrkit.authoring.testing import run_tests
from rdrkit.kb import Case, FeatureSpec, Header, KnowledgeBase
from tests.profiles import examples

SPECS = (
    FeatureSpec("x", "number", -2.0, 2.0),
    FeatureSpec("y", "number", -2.0, 2.0),
    FeatureSpec("b", "bool"),
)
_point = st.tuples(
    st.sampled_from([-2.0, -1.5, -1.0, -0.25, 0.0, 0.3, 1.0, 2.0]), st.floats(-2, 2), st.booleans()
)
_labellings = st.dictionaries(_point, st.sampled_from(["A", "B", "EXPLORE"]), min_size=1, max_size=40)


def _fits(labels):
    cases = [
        LabelledCase("c.csv", i + 2, Case.of(x=x, y=y, b=b), e)
        for i, ((x, y, b), e) in enumerate(labels.items())
    ]
    report = fit(
        KnowledgeBase(header=Header(features=SPECS)), cases, AutoExpert(), features=SPECS, max_passes=50
    )
    assert report.accuracy == 1.0, report.wrong
    assert all(o.passed for o in run_tests(report.kb, cases))


@settings(max_examples=examples(0.6))
@given(_labellings)
# Found by this test: values too close for a rounded threshold, and a subnormal one.
@example({(-2.0, -1.9999999999999998, True): "A", (-2.0, -2.0, True): "B"})
@example({(-2.0, 5e-324, False): "A"})
def test_fit_gets_every_consistent_labelling_right(labels):
    _fits(labels)


@pytest.mark.slow
@settings(max_examples=examples(20))
@given(_labellings)
def test_fit_gets_many_consistent_labellings_right(labels):
    _fits(labels)
