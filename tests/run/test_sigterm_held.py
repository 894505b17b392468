"""``sigterm_held``: a SIGTERM that comes while a run's results are written waits for
them, then is delivered (to whatever handles it then)."""

from __future__ import annotations

import os
import signal

from forcectl.run.signals import sigterm_held


def test_a_sigterm_inside_waits_for_the_end_of_the_block():
    seen: list[str] = []
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: seen.append("delivered"))
    try:
        with sigterm_held():
            os.kill(os.getpid(), signal.SIGTERM)
            seen.append("written")  # the results, while the signal waits
        assert seen == ["written", "delivered"]
    finally:
        signal.signal(signal.SIGTERM, previous)
