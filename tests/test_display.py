"""Knowledge bases and classifications in Jupyter: drawn with Graphviz, as text without it."""

from __future__ import annotations

import shutil

import pytest

import rdrkit.display as display
from rdrkit.engine import classify
from rdrkit.syntax import bundled_kb, parse

HAS_DOT = shutil.which("dot") is not None


@pytest.fixture
def no_dot(monkeypatch):
    monkeypatch.setattr(display.shutil, "which", lambda name: None)


def test_without_graphviz_the_tree_is_the_highlighted_text_of_rdrkit_show(no_dot):
    kb = bundled_kb("mc_full")
    html = kb._repr_html_()
    assert "<svg" not in html and "<pre" in html
    assert "<b>MC-FULL</b> (rdrkit/MountainCar-v0, 3 rules, depth 3)" in html
    assert '<span style="color:#a626a4;font-weight:bold">IF</span>' in html  # the keyword coloured
    assert "GO RIGHT" in html and "[line 16]" in html


def test_a_classification_shows_its_conclusion_and_its_trace(no_dot):
    result = classify(bundled_kb("mc_full"), {"position": -0.5, "velocity": -0.01})
    html = result._repr_html_()
    assert "conclusion: <b>GO LEFT</b> (advice GO LEFT)" in html
    rows = html.split("<tr>")[2:]
    assert len(rows) == len(result.trace) == 3
    assert ">failed<" in rows[1] and ">held<" in rows[2] and "velocity=-0.01" in rows[2]


def test_no_advice_and_no_rule_are_said_plainly(no_dot):
    kb = parse("@no-advice EXPLORE\nIF TRUE: EXPLORE\n")
    assert "(no advice)" in classify(kb, {})._repr_html_()


def test_text_is_escaped():
    kb = parse('@title "<script>alert(1)</script>"\nIF TRUE: EXPLORE\n')
    assert "<script>" not in kb._repr_html_()


@pytest.mark.skipif(not HAS_DOT, reason="needs Graphviz's dot (apt-get install graphviz)")
def test_with_graphviz_the_tree_and_the_path_are_drawn():
    kb = bundled_kb("mc_full")
    assert "<svg" in kb._repr_html_()
    result = classify(kb, {"position": -0.5, "velocity": 0.01})
    svg = display.classification_svg(result)
    assert svg is not None and svg.startswith("<svg") and "palegreen" in svg  # the rules that held


def test_a_tree_too_large_to_draw_is_text(monkeypatch):
    monkeypatch.setattr(display, "MAX_DRAWN", 2)
    html = bundled_kb("mc_full")._repr_html_()
    assert "<svg" not in html and "<pre" in html
