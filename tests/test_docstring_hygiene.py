"""No dated measurement or commit hash in forcectl's docstrings and comments (issue 27).

Dated A/B figures and the commits that measured them belong in ``benchmarks/NOTES.md``
and the generated ``docs/benchmarks.md``; the code's text says what it does and why. A
docstring here is any string statement (module, class, function and attribute docstrings);
a comment is a ``#`` token of the tokenizer, so neither a string value nor code is read.
"""

from __future__ import annotations

import ast
import io
import re
import tokenize
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "forcectl"

DATE = re.compile(r"(?<![\w.])(19|20)\d\d-(0[1-9]|1[0-2])-(0[1-9]|[12]\d|3[01])(?![\w])")
"""YYYY-MM-DD."""

HASH = re.compile(r"(?<![\w.])(?=[0-9a-f]*[0-9])(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}(?![\w])")
"""A token of 7 to 40 lower-case hex digits with at least one digit and one letter
(``67da3af``): what git prints for a commit. A number (digits alone) or a word (letters
alone) is not one."""

ALLOWED: set[str] = set()
"""Tokens that look like a hash or a date but are neither (none so far)."""


def _texts(path: Path) -> list[tuple[int, str]]:
    """``(line, text)`` of every docstring and comment of one module."""
    source = path.read_text(encoding="utf-8")
    out = [
        (node.lineno, node.value.value)
        for node in ast.walk(ast.parse(source))
        if isinstance(node, ast.Expr)
        and isinstance(node.value, ast.Constant)
        and isinstance(node.value.value, str)
    ]
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type == tokenize.COMMENT:
            out.append((token.start[0], token.string))
    return out


def findings(path: Path, root: Path = PACKAGE.parent) -> list[str]:
    """Each date or hash-like token in ``path``'s docstrings and comments, located
    (``path`` relative to ``root``)."""
    out = []
    for line, text in sorted(_texts(path)):
        for pattern, what in ((DATE, "date"), (HASH, "commit hash")):
            for match in pattern.finditer(text):
                if match.group(0) not in ALLOWED:
                    out.append(f"{path.relative_to(root)}:{line}: {what} {match[0]!r}")
    return out


MODULES = sorted(PACKAGE.rglob("*.py"))


def test_the_package_has_modules() -> None:
    assert len(MODULES) > 50


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_date_or_commit_hash_in_docstrings_and_comments(path: Path) -> None:
    assert findings(path) == []


def test_the_patterns_catch_what_they_are_for(tmp_path: Path) -> None:
    module = tmp_path / "forcectl" / "m.py"
    module.parent.mkdir()
    module.write_text(
        '"""Measured 2026-12-19, second stop, against 67da3af: 148 us."""\n'
        "x = 1  # since c4c9891\n"
        'y = "2026-12-19 67da3af"  # a value, not a docstring: not read\n'
        "def f() -> None:\n"
        '    """1e-9 of the limit, 1234567 rows, a deadbeat profile, sha256."""\n'
    )
    assert findings(module, tmp_path) == [
        "forcectl/m.py:1: date '2026-12-19'",
        "forcectl/m.py:1: commit hash '67da3af'",
        "forcectl/m.py:2: commit hash 'c4c9891'",
    ]
