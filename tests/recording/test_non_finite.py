"""JSON has no NaN: a non-finite number in a message is written as null and read back as
NaN (the log stays standard JSON that any tool parses)."""

from __future__ import annotations

import json
import math

from mcap.reader import make_reader

from forcectl.recording.reader import read_log
from forcectl.recording.writer import LogWriter


def test_a_nan_is_written_as_null_and_read_back_as_nan(tmp_path):
    path = tmp_path / "log.mcap"
    log = LogWriter(path)
    message = {
        "t": 0.0,
        "phase": "p",
        "measured": math.nan,
        "true": 1.0,
        "reference": None,
        "lower": None,
        "upper": None,
        "depth": math.inf,
        "tangential": None,
    }
    log.write("/force", 0.0, message)
    log.close()
    with path.open("rb") as f:
        ((_, _, raw),) = [(s, c, m) for s, c, m in make_reader(f).iter_messages(topics=["/force"])]
    decoded = json.loads(raw.data)  # strict JSON: the standard library parses it
    assert decoded["measured"] is None and decoded["depth"] is None
    back = read_log(path)
    assert math.isnan(back.column("/force", "measured")[0])
    assert back.column("/force", "true")[0] == 1.0
