"""The one verified writer: every rewrite of a rule file goes through ``write_verified``.

``rdrkit fmt``, ``rdrkit lint --fix``, the teaching session's saves and ``fit`` all change
files that people wrote by hand, so none of them may write a text that does not parse, that
answers differently from what the change declares, or that loses a comment. The writer
checks the new text *before* anything touches the disk and raises ``RewriteRefused``
(commands exit 2 and write nothing) when a check fails.

API (all keyword arguments optional unless said)::

    write_verified(path, text, *, original=None, expect=None, same_answers_as=None,
                   domain=None, renames=(), booleans=(), expected_sha256=None) -> bool

- ``text``: the new file as rdrkit's text model has it (LF line ends, no byte-order mark).
- ``original``: the file's bytes as read (default: read now). The new bytes get the
  original's line ends (CRLF stays CRLF) and its UTF-8 byte-order mark (``encode_like``).
- ``expect``: the knowledge base the text must read back as, exactly (tree, header and every
  comment in its place). Use it for saves of a tree built in memory (teach, ``fit``) and fmt.
- ``same_answers_as``: the knowledge base the text must *answer* like: every case in the
  domain gets the same conclusion, after ``renames`` (old name -> new name, features and
  conclusions) are applied to it; ``booleans`` are features the change takes to be Boolean;
  ``domain`` overrides the reasoning domain (default: the header's or ``@env``'s features).
  The comments, as a multiset, must be the ones of ``same_answers_as``.
- ``expected_sha256``: the hash of the bytes the caller read; when the file on disk no longer
  has it (an outside edit, even one that keeps size and mtime), the write is refused.

Returns False (and writes nothing) when the bytes would not change. The check of answers is
exact (``rdrkit.lint.reasoning``) up to a work budget; beyond it, dense random and boundary
cases are compared instead (``answer_difference``). ``verify`` runs the checks alone.
"""

from __future__ import annotations

import hashlib
import os
from collections import Counter
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import replace
from typing import TYPE_CHECKING

from rdrkit.errors import RdrkitError
from rdrkit.kb import Case, Comments, KnowledgeBase, Node

if TYPE_CHECKING:
    from rdrkit.conditions import Condition
    from rdrkit.lint.reasoning import Context, Domain

__all__ = [
    "RewriteRefused",
    "write_verified",
    "verify",
    "encode_like",
    "comments_of",
    "renamed",
    "answer_difference",
    "default_domain",
    "with_booleans",
    "sampled_difference",
    "sha256_of",
    "conclusion_of",
]

_BOM = b"\xef\xbb\xbf"


class RewriteRefused(RdrkitError, ValueError):
    """A rewrite that would break the file or change it beyond what was declared; nothing was written."""


def encode_like(text: str, original: bytes | None) -> bytes:
    """``text`` (LF, no BOM) as bytes with ``original``'s line ends and byte-order mark."""
    data = text
    if original:
        crlf = original.count(b"\r\n")
        if crlf and crlf * 2 >= original.count(b"\n"):
            data = data.replace("\n", "\r\n")
        elif b"\n" not in original and b"\r" in original:
            data = data.replace("\n", "\r")
    out = data.encode("utf-8")
    if original and original.startswith(_BOM) and not out.startswith(_BOM):
        out = _BOM + out
    return out


def comments_of(kb: KnowledgeBase) -> Counter[str]:
    """Every comment of ``kb``, as a multiset of their texts (stripped)."""
    found: list[str] = []

    def add(c: Comments) -> None:
        found.extend(c.leading)
        if c.trailing is not None:
            found.append(c.trailing)

    add(kb.header.comments)
    for _, c in kb.header.line_comments:
        add(c)
    found.extend(kb.trailing_comments)
    for _, node in kb.nodes():
        add(node.comments)
        add(node.true_comments)
        add(node.false_comments)
    return Counter(t.strip() for t in found)


def _rename_condition(c: Condition, names: dict[str, str]) -> Condition:
    """``c`` with its features renamed, and its category values (a value fix: ``gren`` -> ``green``)."""
    from rdrkit.conditions import And, Compare, Feature, FeatureTest, Group, Member, Not, Or, Symbol

    if isinstance(c, FeatureTest):
        return replace(c, name=names.get(c.name, c.name))
    if isinstance(c, Compare):
        sides = [
            replace(s, name=names.get(s.name, s.name)) if isinstance(s, (Feature, Symbol)) else s
            for s in (c.left, c.right)
        ]
        return replace(c, left=sides[0], right=sides[1])
    if isinstance(c, Member):
        items = tuple(
            replace(i, name=names.get(i.name, i.name)) if isinstance(i, (Feature, Symbol)) else i
            for i in c.items
        )
        return replace(
            c, feature=replace(c.feature, name=names.get(c.feature.name, c.feature.name)), items=items
        )
    if isinstance(c, Not):
        return replace(c, operand=_rename_condition(c.operand, names))
    if isinstance(c, Group):
        return replace(c, inner=_rename_condition(c.inner, names))
    if isinstance(c, (And, Or)):
        return replace(c, operands=tuple(_rename_condition(o, names) for o in c.operands))
    return c


def renamed(kb: KnowledgeBase, renames: Iterable[tuple[str, str]]) -> KnowledgeBase:
    """``kb`` with features and conclusions renamed (old -> new); iterative over nodes."""
    names = dict(renames)
    if not names or kb.root is None:
        return kb
    order = list(kb.nodes())
    built: dict[str, Node] = {}
    for path, node in reversed(order):  # children before their parents
        built[path] = replace(
            node,
            condition=_rename_condition(node.condition, names),
            conclusion=names.get(node.conclusion, node.conclusion),
            true=built.get(path + "T"),
            false=built.get(path + "F"),
        )
    return replace(kb, root=built[""])


def with_booleans(domain: Domain, booleans: Iterable[str] = ()) -> Domain:
    """``domain`` with ``booleans`` taken to be Boolean features (a fix's declaration)."""
    from rdrkit.lint.reasoning import Domain

    extra = set(booleans) - domain.booleans
    if not extra:
        return domain
    return Domain({k: v for k, v in domain.regions.items() if k not in extra}, domain.booleans | extra)


def default_domain(kb: KnowledgeBase, booleans: Iterable[str] = ()) -> Domain:
    """The cases a knowledge base is for: its header's (or ``@env``'s) features, Booleans inferred."""
    from rdrkit.lint.context import LintContext, schema_of

    return with_booleans(LintContext(kb.source, "", kb, schema_of(kb)).domain, booleans)


class _Budget(Exception):
    pass


def _terminals(
    kb: KnowledgeBase, start: Context, spent: list[int], limit: int
) -> Iterator[tuple[Context, str | None]]:
    """(context, conclusion) of every satisfiable way a case can leave ``kb``'s tree from ``start``."""
    stack: list[tuple[Node | None, Context, str | None]] = [(kb.root, start, None)]
    while stack:
        node, ctx, concl = stack.pop()
        if node is None:
            yield ctx, concl
            continue
        spent[0] += 1
        if spent[0] > limit:
            raise _Budget
        falls = ctx.assume(node.condition, False)
        if _satisfiable(falls):
            stack.append((node.false, falls, concl))
        fires = ctx.assume(node.condition, True)
        if _satisfiable(fires):
            stack.append((node.true, fires, node.conclusion))


def _satisfiable(ctx: Context) -> bool:
    box = ctx.solution()
    return box is not None and all(box.values())  # an empty region is no solution


def _features(kb: KnowledgeBase) -> list[str]:
    from rdrkit.conditions import features_read

    seen: dict[str, None] = {}
    for _, node in kb.nodes():
        seen.update(dict.fromkeys(features_read(node.condition)))
    return list(seen)


def answer_difference(
    old: KnowledgeBase, new: KnowledgeBase, domain: Domain, *, budget: int = 40_000, samples: int = 3000
) -> Case | None:
    """A case of ``domain`` on which the two trees conclude differently, or None when none does.

    Exact while the product walk of the two trees stays within ``budget`` node visits; then
    ``samples`` seeded random cases plus every boundary value of every comparison decide. A
    difference the exact walk claims counts only when the trees' evaluation confirms it on
    the witness; 256 random and boundary cases are tried as well in every case.
    """
    spent = [0]
    features = sorted(set(_features(old)) | set(_features(new)))
    if old.header.multiple or new.header.multiple:
        return _multiple_difference(old, new, domain, features, samples)
    try:
        for ctx, c1 in _terminals(old, domain.top(), spent, budget):
            for ctx2, c2 in _terminals(new, ctx, spent, budget):
                if c2 != c1:
                    case = ctx2.witness(features)
                    # Only a case the evaluator confirms counts: a witness is a claim of the
                    # reasoning, and the trees' own evaluation has the last word.
                    if case is not None and conclusion_of(old, case) != conclusion_of(new, case):
                        return case
    except _Budget:
        return sampled_difference(old, new, domain, features, samples)
    # A backstop against a region the reasoning got wrong: seeded random and boundary cases.
    return sampled_difference(old, new, domain, features, min(samples, 256))


def sampled_difference(
    old: KnowledgeBase, new: KnowledgeBase, domain: Domain, features: Iterable[str], samples: int
) -> Case | None:
    """A differing case among seeded random and boundary cases of ``domain`` (None: none found).

    The cases are ``rdrkit.samples.cases``, tried in order; the trees are compiled
    (``rdrkit.classifier.compile_kb``), which gives what ``conclusion_of`` gives on every
    complete case, and each case has every feature either tree reads.
    """
    from rdrkit.classifier import compile_kb
    from rdrkit.samples import cases, plan_of

    names = sorted(set(features) | set(domain.regions))
    plan = plan_of((old, new), domain, names)
    first, second = compile_kb(old).conclusion, compile_kb(new).conclusion
    for values in cases(plan, samples):
        if first(values) != second(values):
            return Case.of(values)
    return None


def _conclusions(kb: KnowledgeBase, case: Mapping[str, float | bool | str]) -> frozenset[str]:
    from rdrkit.multiple import classify_all

    return frozenset(classify_all(kb, case).conclusions)


def _multiple_difference(
    old: KnowledgeBase, new: KnowledgeBase, domain: Domain, features: list[str], samples: int
) -> Case | None:
    """``answer_difference`` when either tree is ``@kind multiple``: where the sets of
    conclusions differ, exactly (``rdrkit.authoring.semdiff_multiple``) while that stays within
    its bound, each witness confirmed by classification; seeded sampled cases as well."""
    from rdrkit.authoring.semdiff_multiple import multiple_diff
    from rdrkit.errors import RdrValueError
    from rdrkit.samples import cases, plan_of

    try:
        for change in multiple_diff(old, new, domain, features):
            if _conclusions(old, change.witness) != _conclusions(new, change.witness):
                return change.witness
        samples = min(samples, 256)
    except RdrValueError:  # too many regions to decide exactly: the sampled cases decide
        pass
    names = sorted(set(features) | set(domain.regions))
    for values in cases(plan_of((old, new), domain, names), samples):
        if _conclusions(old, values) != _conclusions(new, values):
            return Case.of(values)
    return None


def conclusion_of(kb: KnowledgeBase, case: Mapping[str, float | bool | str]) -> str | None:
    """``classify(kb, case).conclusion`` without the trace (the sampled check runs it often)."""
    from rdrkit.conditions import evaluate

    node, conclusion = kb.root, None
    while node is not None:
        if evaluate(node.condition, case):
            conclusion, node = node.conclusion, node.true
        else:
            node = node.false
    return conclusion


def _located(what: str, source: str) -> str:
    return f"{source}: {what}; nothing was written"


def verify(
    text: str,
    source: str,
    *,
    expect: KnowledgeBase | None = None,
    same_answers_as: KnowledgeBase | None = None,
    domain: Domain | None = None,
    renames: Iterable[tuple[str, str]] = (),
    booleans: Iterable[str] = (),
) -> KnowledgeBase:
    """The knowledge base ``text`` reads as, after the checks of ``write_verified``; else ``RewriteRefused``."""
    from rdrkit.syntax import parse

    try:
        kb = parse(text, source)
    except RdrkitError as err:
        raise RewriteRefused(_located(f"the new text would not parse ({err})", source)) from None
    if expect is not None and kb != expect:
        raise RewriteRefused(_located("the new text would not read back as the intended tree", source))
    if same_answers_as is not None:
        renames = tuple(renames)
        old = renamed(same_answers_as, renames)

        def bare(h):  # the header without its comments (a fix may move a comment)
            return replace(h, comments=Comments(), line_comments=())

        if bare(kb.header) != bare(old.header):
            raise RewriteRefused(_located("the change would alter the header", source))
        lost = comments_of(same_answers_as) - comments_of(kb)
        if lost:
            raise RewriteRefused(
                _located(f"{sum(lost.values())} comment(s) would be lost (#{next(iter(lost))})", source)
            )
        dom = domain if domain is not None else default_domain(old, booleans)
        case = answer_difference(old, kb, dom)
        if case is not None:
            from rdrkit.engine import classify
            from rdrkit.syntax import format_case

            if old.header.multiple or kb.header.multiple:
                from rdrkit.multiple import classify_all

                before = ", ".join(classify_all(old, case).conclusions) or None
                after = ", ".join(classify_all(kb, case).conclusions) or None
            else:
                before, after = classify(old, case).conclusion, classify(kb, case).conclusion
            raise RewriteRefused(
                _located(
                    f"the change would alter an answer: the case {format_case(case)} "
                    f"would get {after or 'no conclusion'} instead of {before or 'no conclusion'}",
                    source,
                )
            )
    return kb


def sha256_of(path: str | os.PathLike[str]) -> str | None:
    """The SHA-256 of the file's bytes (None when it does not exist)."""
    try:
        with open(path, "rb") as f:
            return hashlib.sha256(f.read()).hexdigest()
    except FileNotFoundError:
        return None


def write_verified(
    path: str | os.PathLike[str],
    text: str,
    *,
    original: bytes | None = None,
    expect: KnowledgeBase | None = None,
    same_answers_as: KnowledgeBase | None = None,
    domain: Domain | None = None,
    renames: Iterable[tuple[str, str]] = (),
    booleans: Iterable[str] = (),
    expected_sha256: str | None = None,
) -> bool:
    """Check ``text`` (see the module docstring), then write it atomically; False when unchanged."""
    from rdrkit.fileio import write_atomic_bytes

    source = str(path)
    if original is None:
        try:
            with open(path, "rb") as f:
                original = f.read()
        except FileNotFoundError:
            original = None
    if expected_sha256 is not None:
        now = sha256_of(path)
        if now != expected_sha256:
            raise RewriteRefused(_located("the file was changed on disk since it was read", source))
    verify(
        text,
        source,
        expect=expect,
        same_answers_as=same_answers_as,
        domain=domain,
        renames=renames,
        booleans=booleans,
    )
    data = encode_like(text, original)
    if original is not None and data == original:
        return False
    write_atomic_bytes(path, data)
    return True
