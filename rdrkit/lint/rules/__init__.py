"""The lint rules, one module each, in code order. The list is explicit: no discovery."""

from __future__ import annotations

from rdrkit.lint.rule import Rule
from rdrkit.lint.rules import (
    constant_out_of_range,
    cornerstone_not_excluded,
    cornerstone_not_reaching_node,
    cornerstone_out_of_range,
    dead_conclusion,
    inconsistent_indentation,
    invalid_suppression,
    missing_cornerstone,
    non_canonical_format,
    redundant_exception,
    schema_mismatch,
    syntax_error,
    tab_indentation,
    type_mismatch,
    unknown_conclusion,
    unknown_feature,
    unreachable_node,
    unsatisfiable_condition,
)

__all__ = ["RULES", "rule_by"]

RULES: tuple[Rule, ...] = (
    syntax_error.RULE,
    invalid_suppression.RULE,
    unsatisfiable_condition.RULE,
    unreachable_node.RULE,
    dead_conclusion.RULE,
    redundant_exception.RULE,
    unknown_feature.RULE,
    unknown_conclusion.RULE,
    type_mismatch.RULE,
    constant_out_of_range.RULE,
    schema_mismatch.RULE,
    cornerstone_not_reaching_node.RULE,
    cornerstone_not_excluded.RULE,
    missing_cornerstone.RULE,
    cornerstone_out_of_range.RULE,
    tab_indentation.RULE,
    inconsistent_indentation.RULE,
    non_canonical_format.RULE,
)


def rule_by(key: str) -> Rule | None:
    """The rule with this code or name (case-insensitive code), or None."""
    for rule in RULES:
        if key == rule.name or key.upper() == rule.code:
            return rule
    return None
