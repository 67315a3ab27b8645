"""The model's frozen values keep Python's contracts: equal values hash equal, nothing is
writable, and every value the parser builds went through its class's ``__init__``."""

import dataclasses

import pytest
from hypothesis import given, settings

from rdrkit import conditions, engine, kb
from rdrkit.conditions import Compare, Feature, Number, walk
from rdrkit.kb import KnowledgeBase, Node
from rdrkit.syntax import format_kb, parse
from tests.profiles import examples
from tests.strategies import knowledge_bases


def _value_classes():
    for module in (conditions, kb, engine):
        for name in module.__all__:
            obj = getattr(module, name)
            if isinstance(obj, type) and dataclasses.is_dataclass(obj):
                yield obj


@pytest.mark.parametrize("cls", list(_value_classes()), ids=lambda c: c.__name__)
def test_values_are_frozen_and_slotted(cls):
    assert cls.__dataclass_params__.frozen
    assert "__slots__" in cls.__dict__ and "__dict__" not in dir(cls)


@settings(max_examples=examples(0.5))
@given(knowledge_bases())
def test_equal_trees_hash_equal(written):
    again = parse(format_kb(written))  # the same tree, with spans this time
    assert again == written
    assert hash(again) == hash(written)
    assert hash(again.root) == hash(written.root)
    assert len({again.root, written.root}) == 1


def test_nodes_are_usable_as_keys():
    a = Node(Compare(Feature("velocity"), ">", Number(0)), "GO RIGHT")
    b = Node(Compare(Feature("velocity"), ">", Number(0.0, "0")), "GO RIGHT", span=None)
    other = Node(Compare(Feature("velocity"), ">", Number(1)), "GO RIGHT")
    assert a == b and hash(a) == hash(b)
    assert {a: 1}[b] == 1 and other not in {a}
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.conclusion = "GO LEFT"  # type: ignore[misc]  # writing a frozen field is what is tested


def test_parsed_numbers_went_through_init():
    parsed = parse("IF velocity > 0.50: GO RIGHT\n")
    numbers = [c.right for c in walk(parsed.root.condition) if isinstance(c, Compare)]
    assert numbers == [Number(0.5, "0.50")] and numbers[0].value == 0.5
    assert not hasattr(numbers[0], "__dict__")
    assert Number(0.5).text == "0.5"  # __post_init__ spells a number given without text
    assert isinstance(parsed, KnowledgeBase)
