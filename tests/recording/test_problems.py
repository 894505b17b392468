"""The /problem channel: bit-exact round trip through a real MCAP file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from forcectl.recording.problems import decode_problem, encode_problem
from forcectl.recording.reader import LogError, read_log
from forcectl.recording.writer import LogWriter
from forcectl.solvers import HierarchicalProblem, Level


def _problem(rng: np.random.Generator) -> HierarchicalProblem:
    n = 5
    box = Level(np.eye(n), -rng.uniform(1, 2, n), rng.uniform(1, 2, n), "box")
    one_sided = Level(rng.standard_normal((2, n)), [-np.inf, 0.3], [1e-300, np.inf], "sided")
    empty = Level(np.zeros((0, n)), np.zeros(0), np.zeros(0), "empty")
    b = rng.standard_normal(3)
    task = Level(rng.standard_normal((3, n)) * 1e-7, b, b, "tiny rows")
    return HierarchicalProblem([box, one_sided, empty, task])


def test_encode_decode_is_bit_exact_with_infinities_and_empty_levels():
    problem = _problem(np.random.default_rng(0))
    back = decode_problem(encode_problem(problem))
    assert [lv.name for lv in back.levels] == ["box", "sided", "empty", "tiny rows"]
    for a, b in zip(problem.levels, back.levels, strict=True):
        assert a.A.shape == b.A.shape
        assert a.A.tobytes() == b.A.tobytes()
        assert a.lower.tobytes() == b.lower.tobytes()
        assert a.upper.tobytes() == b.upper.tobytes()
    assert np.isneginf(back.levels[1].lower[0]) and np.isposinf(back.levels[1].upper[1])


def test_problems_survive_an_mcap_file(tmp_path: Path):
    rng = np.random.default_rng(1)
    problems = [_problem(rng) for _ in range(3)]
    writer = LogWriter(tmp_path / "log.mcap")
    for k, p in enumerate(problems):
        writer.write("/problem", 0.004 * k, {"t": 0.004 * k, "phase": "wipe", **encode_problem(p)})
    writer.close()
    read = read_log(tmp_path / "log.mcap").problems()
    assert [(t, phase) for t, phase, _ in read] == [(0.004 * k, "wipe") for k in range(3)]
    for original, (_, _, back) in zip(problems, read, strict=True):
        x = rng.standard_normal(5)
        assert np.array_equal(original.residuals(x), back.residuals(x))


def test_a_truncated_matrix_is_a_log_error(tmp_path: Path):
    message = encode_problem(_problem(np.random.default_rng(2)))
    message["levels"][0]["rows"] = 4  # A still holds 5 rows of 5 values
    with pytest.raises(ValueError, match="expected 4×5"):
        decode_problem(message)
    writer = LogWriter(tmp_path / "log.mcap")
    writer.write("/problem", 0.0, {"t": 0.0, "phase": "p", **message})
    writer.close()
    with pytest.raises(LogError, match="malformed"):
        read_log(tmp_path / "log.mcap").problems()
