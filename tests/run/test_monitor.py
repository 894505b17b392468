"""PathWatch: one warning per phase, for a growing error or a stalled path."""

import pytest

from forcectl.run.monitor import PathWatch

TS = 0.004


def _feed(watch, s_of_t, error_of_t=lambda t: 0.0, seconds=3.0, s_end=10.0):
    out = []
    for k in range(round(seconds / TS)):
        t = k * TS
        msg = watch.update(t, s_of_t(t), error_of_t(t), s_end)
        if msg is not None:
            out.append((t, msg))
    return out


def test_progressing_path_is_quiet():
    watch = PathWatch("wipe", 0.01, sd_max=0.1)
    assert _feed(watch, lambda t: 0.1 * t) == []


def test_error_above_limit_warns_once_with_phase_and_time():
    watch = PathWatch("wipe", 0.01, sd_max=0.1)
    warnings = _feed(watch, lambda t: 0.1 * t, lambda t: 0.005 * t)  # crosses 10 mm at t = 2 s
    assert len(warnings) == 1
    t, msg = warnings[0]
    assert 2.0 < t <= 2.0 + 2 * TS
    assert "wipe" in msg and "path error" in msg and f"t = {t:.2f} s" in msg


def test_stall_warns_once():
    watch = PathWatch("wipe", 0.01, sd_max=0.1)
    warnings = _feed(watch, lambda t: min(0.1 * t, 0.05))  # stops at t = 0.5 s
    assert len(warnings) == 1
    assert "stalled" in warnings[0][1]


def test_stopping_at_the_end_of_the_path_is_not_a_stall():
    watch = PathWatch("wipe", 0.01, sd_max=0.1)
    assert _feed(watch, lambda t: min(0.1 * t, 0.05), s_end=0.05) == []


def test_stalled_for_counts_from_the_first_window_without_progress() -> None:
    """Windows of 1 s: moving for 2 s, then still; the stall is dated from the start of the
    first still window, and forgotten once the path moves again."""
    watch = PathWatch("wipe", error_limit=0.01, sd_max=0.1)
    s = 0.0
    for k in range(0, 601):  # 6 s at 10 ms
        t = 0.01 * k
        if t < 2.0 or t >= 5.0:
            s += 0.1 * 0.01
        watch.update(t, s, None, s_end=10.0)
        if t == pytest.approx(4.0):
            assert watch.stalled_for(t) == pytest.approx(2.0)  # from the window starting at 2 s
    assert watch.stalled_for(6.0) == 0.0  # moving again over the last window
