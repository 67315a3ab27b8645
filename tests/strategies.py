"""Reusable hypothesis strategies for rdrkit values: conditions, cases, headers, whole trees.

Everything generated is *writable*: ``format_kb`` can write it and ``parse`` reads back the
same value (so ``parse(format_kb(kb)) == kb`` is a property to test, not an assumption).
Conditions come in the shape the parser builds (an ``And`` inside an ``And``, or an ``Or``
inside an ``And``, only inside a ``Group``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from hypothesis import strategies as st

from rdrkit.conditions import And, Compare, Feature, FeatureTest, Group, Not, Number, Or, Truth
from rdrkit.kb import Case, Comments, ConclusionSpec, FeatureSpec, Header, KnowledgeBase, Node, Provenance

__all__ = [
    "feature_names",
    "conclusions",
    "numbers",
    "conditions",
    "cases",
    "provenances",
    "comment_texts",
    "comments",
    "headers",
    "trees",
    "knowledge_bases",
    "conditions_on",
    "rdr_pieces",
    "rule_like_texts",
    "mutate",
]

_KEYWORDS = {"IF", "AND", "OR", "NOT", "TRUE", "FALSE"}
_LOWER = {k.lower() for k in _KEYWORDS}

feature_names = st.from_regex(r"[a-z][a-z0-9_]{0,5}(-[a-z0-9_]{1,4}){0,2}", fullmatch=True).filter(
    lambda n: n not in _LOWER
)
_word = st.from_regex(r"[A-Z][A-Z0-9_]{0,5}(-[A-Z0-9_]{1,3})?", fullmatch=True).filter(
    lambda w: w not in _KEYWORDS
)
conclusions = st.lists(_word, min_size=1, max_size=3).map(" ".join)
_finite = st.floats(allow_nan=False, allow_infinity=False)


@st.composite
def numbers(draw) -> Number:
    """A number literal, spelt canonically or as an author might (``.5``, ``1e-3``, ``+2``)."""
    value = draw(
        st.one_of(
            _finite,
            st.integers(-(10**6), 10**6).map(float),
            st.sampled_from([0.5, -0.53, 0.001, 1e-3, 2.5e10]),
        )
    )
    spelling = draw(st.sampled_from(["canonical", "repr", "exp", "plus"]))
    if spelling == "repr":
        text = repr(value)
    elif spelling == "exp":
        text = f"{value:e}"
    elif spelling == "plus" and not repr(value).startswith("-"):
        text = "+" + repr(value)
    else:
        return Number(value)
    return Number(float(text), text)


_ops = st.sampled_from(["<", "<=", ">", ">=", "==", "!="])


def _leaves():
    feature = feature_names.map(Feature)
    return st.one_of(
        st.builds(Compare, feature, _ops, numbers()),
        st.builds(Compare, numbers(), _ops, feature),
        st.builds(Compare, numbers(), _ops, numbers()),
        st.booleans().map(Truth),
        feature_names.map(FeatureTest),
    )


def _extend(inner):
    # What may stand as an operand without parentheses: NOT binds tightest, then AND, then OR.
    unit = st.one_of(inner.filter(lambda c: not isinstance(c, (And, Or))), inner.map(Group))
    conj = st.lists(unit, min_size=2, max_size=4).map(lambda xs: And(tuple(xs)))
    disj_operand = st.one_of(unit, conj)
    return st.one_of(
        unit.map(Not),
        conj,
        st.lists(disj_operand, min_size=2, max_size=4).map(lambda xs: Or(tuple(xs))),
        inner.map(Group),
    )


conditions = st.recursive(_leaves(), _extend, max_leaves=8)

_values = st.one_of(st.booleans(), _finite, st.integers(-1000, 1000).map(float))
cases = st.dictionaries(feature_names, _values, max_size=5).map(lambda d: Case(tuple(d.items())))

# Comment text: anything on one line, as the parser keeps it (trailing spaces dropped).
comment_texts = st.text(
    st.characters(blacklist_categories=("Cs", "Cc", "Zl", "Zp"), blacklist_characters="\n\r\x85"),
    max_size=20,
).map(str.rstrip)
_free_text = st.text(st.characters(blacklist_categories=("Cs",)), max_size=20)


@st.composite
def comments(draw, blank: bool = True) -> Comments:
    """Comments of one piece of syntax; ``blank=False`` when nothing can come before it."""
    leading = tuple(draw(st.lists(comment_texts, max_size=2)))
    trailing = draw(st.none() | comment_texts)
    return Comments(leading, trailing, draw(st.booleans()) if blank else False)


provenances = st.builds(
    Provenance,
    by=_free_text,
    at=st.none() | st.sampled_from(["2026-12-13T10:00:00Z", "yesterday at noon"]) | _free_text,
    episode=st.none() | st.integers(0, 10**6),
    step=st.none() | st.integers(0, 10**6),
    note=st.none() | _free_text,
)


@st.composite
def _feature_spec(draw, name: str) -> FeatureSpec:
    kind = draw(st.sampled_from(["number", "bool"]))
    description = draw(st.none() | _free_text)
    if kind == "bool":
        return FeatureSpec(name, "bool", description=description)
    low = high = None
    if draw(st.booleans()):
        low, high = sorted(draw(st.tuples(_finite, _finite)))
    values = draw(st.none() | st.lists(_finite, min_size=1, max_size=4).map(tuple))
    return FeatureSpec(name, "number", low, high, values, description)


_env_ids = st.from_regex(r"[A-Za-z0-9_.:-]{1,8}/[A-Za-z0-9_.:-]{1,12}", fullmatch=True)


@st.composite
def headers(draw) -> Header:
    """A header with any of its lines, and comments that belong to those lines."""
    names = draw(st.lists(feature_names, max_size=3, unique=True))
    concl = draw(st.lists(conclusions, max_size=3, unique=True))
    meta_keys = draw(st.lists(feature_names, max_size=2, unique=True))
    h = Header(
        title=draw(st.none() | _free_text),
        description=draw(st.none() | _free_text),
        env=draw(st.none() | _env_ids),
        source=draw(st.none() | _free_text),
        features=tuple(draw(_feature_spec(n)) for n in names),
        conclusions=tuple(
            ConclusionSpec(c, draw(st.none() | st.integers(0, 20)), draw(st.none() | _free_text))
            for c in concl
        ),
        no_advice=draw(st.none() | conclusions),
        meta=tuple((k, draw(_free_text)) for k in meta_keys),
    )
    from rdrkit.syntax.formatter import _header_lines

    keys = [key for key, _ in _header_lines(h)]
    if not keys:
        return h
    line_comments = []
    for i, key in enumerate(keys):
        c = draw(comments())
        if i == 0:  # the first line's leading comments are the header's own
            c = Comments((), c.trailing, False)
        if c != Comments():
            line_comments.append((key, c))
    top = Comments(tuple(draw(st.lists(comment_texts, max_size=2))))
    return replace(h, comments=top, line_comments=tuple(line_comments))


def conditions_on(names: Sequence[str], values: Sequence[float]) -> st.SearchStrategy:
    """Conditions over a few features and numbers only, so that cases drawn from the same
    values often satisfy them and reach deep rules (for the classifiers' tests)."""
    feature = st.sampled_from(tuple(names)).map(Feature)
    number = st.sampled_from(tuple(values)).map(Number)
    leaves = st.one_of(
        st.builds(Compare, feature, _ops, number),
        st.builds(Compare, number, _ops, feature),
        st.builds(Compare, number, _ops, number),
        st.booleans().map(Truth),
        st.sampled_from(tuple(names)).map(FeatureTest),
    )
    return st.recursive(leaves, _extend, max_leaves=4)


@st.composite
def trees(
    draw, max_nodes: int = 6, blank_root: bool = True, condition: st.SearchStrategy | None = None
) -> Node | None:
    """A tree of up to ``max_nodes`` rules, grown by filling random empty slots.

    ``condition`` draws the rules' conditions (default: ``conditions``)."""
    n = draw(st.integers(0, max_nodes))
    if n == 0:
        return None
    # parent index and slot of each node after the root
    links: list[tuple[int, str]] = []
    free = [(0, "true"), (0, "false")]
    for i in range(1, n):
        parent, slot = free.pop(draw(st.integers(0, len(free) - 1)))
        links.append((parent, slot))
        free += [(i, "true"), (i, "false")]
    children: dict[int, dict[str, int]] = {}
    for child, (parent, slot) in enumerate(links, start=1):
        children.setdefault(parent, {})[slot] = child
    made: dict[int, Node] = {}
    for i in reversed(range(n)):
        kids = children.get(i, {})
        true = made.pop(kids["true"]) if "true" in kids else None
        false = made.pop(kids["false"]) if "false" in kids else None
        made[i] = Node(
            draw(conditions if condition is None else condition),
            draw(conclusions),
            true,
            false,
            cornerstone=draw(st.none() | cases),
            provenance=draw(st.none() | provenances),
            comments=draw(comments(blank=blank_root or i > 0)),
            true_comments=draw(comments()) if true is None else Comments(),
            false_comments=draw(comments()) if false is None else Comments(),
        )
    return made[0]


@st.composite
def knowledge_bases(draw, max_nodes: int = 6) -> KnowledgeBase:
    """A whole knowledge base: maybe a header, maybe a tree, maybe comments at the end."""
    header = draw(st.one_of(st.just(Header()), headers()))
    # A blank line before the root needs something above it: a header line.
    root = draw(trees(max_nodes, blank_root=header != Header()))
    trailing = tuple(draw(st.lists(comment_texts, max_size=2)))
    return KnowledgeBase(root, header, trailing)


# Pieces of .rdr syntax, right and wrong, for texts that get far into the parser.
rdr_pieces = st.sampled_from(
    [
        "IF ",
        "NO TRUE NODE",
        "NO FALSE NODE",
        " AND ",
        " OR ",
        "NOT ",
        "(",
        ")",
        ":",
        " ",
        "  ",
        "\t",
        "\n",
        "\n  ",
        "\n    ",
        "x",
        "right-front-close",
        " > ",
        "<=",
        "==",
        "=>",
        "-0.53",
        "1e9",
        ".5",
        "GO LEFT",
        "EXPLORE",
        "TRUE",
        "#c",
        '"s"',
        "@title ",
        "@env a/b",
        "@feature x number [0, 1]",
        "@conclusion A -> 1",
        "@cornerstone x=1",
        "@added by=me",
        "\r\n",
        "\ufeff",
        "\x00",
        "é",
    ]
)
rule_like_texts = st.lists(rdr_pieces, max_size=30).map("".join)


def mutate(text: str, data: st.DataObject) -> str:
    """``text`` with one to three short stretches replaced by pieces of syntax."""
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(text)))
        j = data.draw(st.integers(i, min(len(text), i + 4)))
        text = text[:i] + data.draw(rdr_pieces) + text[j:]
    return text
