"""The verified writer (rdrkit.rewrite): it refuses rather than write a broken or changed file."""

import hashlib

import pytest

from rdrkit.cli import main
from rdrkit.rewrite import RewriteRefused, answer_difference, default_domain, encode_like, write_verified
from rdrkit.syntax import parse

MC = "@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE  # root\n  IF velocity > 0 : GO RIGHT\n"


def _file(tmp_path, text: str, data: bytes | None = None):
    p = tmp_path / "kb.rdr"
    p.write_bytes(data if data is not None else text.encode())
    return p


def test_refuses_text_that_does_not_parse(tmp_path):
    p = _file(tmp_path, MC)
    with pytest.raises(RewriteRefused, match="would not parse"):
        write_verified(p, MC + "    NO FALSE NODE\n  IF x\n", same_answers_as=parse(MC))
    assert p.read_text() == MC


def test_refuses_a_changed_answer_and_names_the_case(tmp_path):
    p = _file(tmp_path, MC)
    changed = MC.replace("velocity > 0", "velocity > 0.01")
    with pytest.raises(RewriteRefused, match=r"would alter an answer: the case .*velocity=") as err:
        write_verified(p, changed, same_answers_as=parse(MC))
    assert "nothing was written" in str(err.value)
    assert p.read_text() == MC


def test_accepts_an_equivalent_text_and_a_declared_rename(tmp_path):
    p = _file(tmp_path, MC)
    same = MC.replace("velocity > 0", "0 < velocity")
    assert write_verified(p, same, same_answers_as=parse(MC))
    typo = MC.replace("GO RIGHT", "GO RIHGT")
    p.write_text(typo)
    with pytest.raises(RewriteRefused):
        write_verified(p, MC, same_answers_as=parse(typo))
    assert write_verified(p, MC, same_answers_as=parse(typo), renames=(("GO RIHGT", "GO RIGHT"),))


def test_refuses_to_lose_a_comment(tmp_path):
    p = _file(tmp_path, MC)
    with pytest.raises(RewriteRefused, match="comment"):
        write_verified(p, MC.replace("  # root", ""), same_answers_as=parse(MC))


def test_keeps_crlf_and_the_byte_order_mark(tmp_path):
    raw = b"\xef\xbb\xbf" + MC.encode().replace(b"\n", b"\r\n")
    p = _file(tmp_path, MC, raw)
    new = MC.replace("velocity > 0", "0 < velocity")
    assert write_verified(p, new, same_answers_as=parse(MC))
    assert p.read_bytes() == b"\xef\xbb\xbf" + new.encode().replace(b"\n", b"\r\n")
    assert encode_like(MC, None) == MC.encode()


def test_refuses_when_the_file_changed_since_it_was_read(tmp_path):
    p = _file(tmp_path, MC)
    seen = hashlib.sha256(p.read_bytes()).hexdigest()
    p.write_text(MC.replace("> 0", "> 1"))  # same size: an mtime check could miss it
    with pytest.raises(RewriteRefused, match="changed on disk"):
        write_verified(p, MC, expect=parse(MC), expected_sha256=seen)


def test_expect_demands_the_exact_tree(tmp_path):
    p = _file(tmp_path, MC)
    with pytest.raises(RewriteRefused, match="intended tree"):
        write_verified(p, MC.replace("# root", "# other"), expect=parse(MC))


def test_exact_and_sampled_difference_agree_on_a_boundary():
    a = parse("IF 1==1: EXPLORE\n  IF velocity >= 0: GO RIGHT\n")
    b = parse("IF 1==1: EXPLORE\n  IF velocity > 0: GO RIGHT\n")
    d = default_domain(a)
    assert answer_difference(a, b, d)["velocity"] == 0
    assert answer_difference(a, b, d, budget=0)["velocity"] == 0  # the boundary cases find it
    assert answer_difference(a, a, d) is None and answer_difference(a, a, d, budget=0) is None


def test_lint_fix_keeps_no_false_node_files_valid(tmp_path, capsys):
    text = (
        "IF 1==1 : EXPLORE\n  IF position < -0.53 : GO RIGHT\n    IF velocity >= 0 : GO RIGHT  # why\n"
        "    NO FALSE NODE\n"
    )
    p = _file(tmp_path, text)
    assert main(["lint", "--fix", str(p)]) == 0
    fixed = p.read_text()
    assert "# why" in fixed and "IF velocity" not in fixed
    assert main(["check", str(p)]) == 0
    assert "applied 1 fix" in capsys.readouterr().err


def test_fmt_keeps_crlf(tmp_path):
    p = _file(tmp_path, "", b"IF 1==1:A\r\n  IF x>0:B\r\n")
    assert main(["fmt", str(p)]) == 0
    assert p.read_bytes() == b"IF 1 == 1: A\r\n  IF x > 0: B\r\n"
    assert main(["fmt", "--check", str(p)]) == 0
