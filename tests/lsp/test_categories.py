"""The language server speaks categories: it completes a category's values and hovers them."""

from __future__ import annotations

from rdrkit.lsp.analysis import analyse
from rdrkit.lsp.language import completions, hover

TEXT = (
    "@feature weather category {sunny, rain, snow}\n"
    "@feature temperature number\n"
    '@conclusion "Iris-setosa" -> 0\n'
    "@conclusion GO LEFT -> 1\n"
    "IF 1==1: EXPLORE\n"
    "  IF weather == rain AND temperature < 0: GO LEFT\n"
    "    @cornerstone weather=rain, temperature=-1\n"
)


def _labels(text: str, line: int, column: int) -> list[str]:
    return [c.label for c in completions(analyse(text, "t.rdr"), line, column)]


def test_a_category_s_values_are_completed_where_a_value_goes():
    values = ["sunny", "rain", "snow"]
    assert _labels(TEXT + "  IF weather != ", 8, 17) == values
    assert _labels(TEXT + "  IF weather not in {sunny, ", 8, 29) == values
    assert _labels(TEXT + "    @cornerstone weather=", 8, 26) == values
    # a number feature's comparison completes features, keywords and conclusions, not values
    assert "sunny" not in _labels(TEXT + "  IF temperature < ", 8, 20)


def test_a_label_that_is_no_bare_word_is_completed_in_quotes():
    labels = _labels(TEXT + "  IF temperature > 30: ", 8, 24)
    assert '"Iris-setosa"' in labels and "GO LEFT" in labels and "EXPLORE" in labels


def test_hover_names_a_category_and_its_values():
    a = analyse(TEXT, "t.rdr")
    line = a.lines[5]
    on_feature = hover(a, 6, line.index("weather") + 2)
    assert on_feature is not None and "category, values sunny, rain, snow" in on_feature
    on_value = hover(a, 6, line.index("rain") + 2)
    assert on_value is not None and "a value of the category **weather**" in on_value
    corner = a.lines[6]
    on_corner = hover(a, 7, corner.index("rain") + 2)
    assert on_corner is not None and "**weather**" in on_corner


def test_the_header_s_new_words_are_completed():
    # @kind takes single or multiple; @feature NAME takes a type, category among them.
    assert _labels("@kind ", 1, 7) == ["single", "multiple"]
    assert _labels("@kind mu", 1, 9) == ["single", "multiple"]  # the client filters by prefix
    assert _labels("@feature weather ", 1, 18) == ["number", "bool", "category"]
    assert _labels("@title ", 1, 8) == []  # free text: nothing to offer


def test_a_category_feature_is_followed_by_its_tests():
    after = _labels(TEXT + "  IF weather ", 8, 14)
    assert after[:4] == ["==", "!=", "in {", "not in {"]
    assert "<" not in after  # a category has no order
    assert _labels(TEXT + "  IF temperature < 0 AND (weather ", 8, 37)[:1] == ["=="]
    # a number feature is not offered the set tests first (its comparisons are typed as usual)
    assert _labels(TEXT + "  IF temperature ", 8, 18)[:1] != ["=="]
