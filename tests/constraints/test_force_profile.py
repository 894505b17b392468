"""Force profiles (``constraints.profile``): a force reference or bound that follows the
phase's time or the path's s. Values against the profiles' own formulas typed in here;
the rows follow the profile every cycle (4.16 with this cycle's f_ref); a ramp reference
is tracked with the lag the force loop's dynamics (4.14) give a ramp, r (δ1 + δ2), on the
kinematic plant with K = K_amb; a table over s is the log's reference at the log's s; and
a profile with a jump, bounds that cross, two kinds at once are located errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from forcectl.api import load, run
from forcectl.cli import app
from forcectl.constraints.force import ForceBounds, ForceReference
from forcectl.constraints.profile import Profile, ProfileSpec
from forcectl.errors import SpecError
from tests.constraints.ctxhelp import random_context
from tests.constraints.test_force import thesis_row
from tests.locations import TASKS, line_of

WIPE = TASKS / "wipe_circle.yaml"
SHORT = "phases.wipe.path.circle.turns=0.3"


def profile(**spec) -> Profile:
    return Profile(ProfileSpec.model_validate(spec))


def test_a_ramp_a_smooth_step_and_a_table_have_their_formulas_values():
    ramp = profile(ramp={"start": 1, "end": 3, "duration": 2, "at": 0.5})
    for t in (0.0, 0.5, 1.0, 2.0, 2.5, 9.0):
        u = min(1.0, max(0.0, (t - 0.5) / 2))
        assert ramp.value(t, 123.0) == pytest.approx(1 + 2 * u)
    step = profile(smooth_step={"start": 1, "end": 3, "duration": 2})
    for t in (0.0, 0.3, 1.0, 1.7, 2.0, 5.0):
        u = min(1.0, max(0.0, t / 2))
        assert step.value(t, 0.0) == pytest.approx(1 + 2 * (3 * u**2 - 2 * u**3))
    h = 1e-6  # the smooth step starts and ends with no slope (bumpless in ḟ_ref too)
    assert abs(step.value(h, 0) - step.value(0, 0)) / h < 1e-5
    assert abs(step.value(2, 0) - step.value(2 - h, 0)) / h < 1e-5
    table = profile(table={"of": "s", "points": [[0, 5], [math.pi, 8], [2 * math.pi, 5]]})
    for s in (-1.0, 0.0, 1.0, math.pi, 4.0, 7.0):
        expected = 5 + 3 * (1 - abs(min(max(s, 0), 2 * math.pi) - math.pi) / math.pi)
        assert table.value(99.0, s) == pytest.approx(expected)


def test_the_rows_follow_the_profile_every_cycle():
    """Each cycle's row is (4.18–4.19) with that cycle's f_ref (the profile at its time)."""
    ramp = profile(ramp={"start": 1, "end": 3, "duration": 2})
    c = ForceReference(1.0, 0.03, 0.004, 1000.0, profile=ramp)
    rng = np.random.default_rng(3)
    for t in (0.0, 0.7, 1.4, 3.0):
        ctx = random_context(rng, n_paths=1)
        ctx.phase_time = t
        c.follow(ctx)
        rows = c.rows(ctx)
        _, b = thesis_row(ctx, 1 + min(t, 2.0), 0.03, 0.004, 1000.0)
        np.testing.assert_allclose(rows.lower, [b], rtol=1e-12, atol=1e-12)
    bounds = ForceBounds(
        1.0,
        5.0,
        0.03,
        0.004,
        1000.0,
        profiles=(None, profile(ramp={"start": 5, "end": 8, "duration": 1})),
    )
    ctx = random_context(rng, n_paths=1)
    ctx.phase_time = 0.5
    bounds.follow(ctx)
    assert (bounds.lower, bounds.upper) == (1.0, 6.5)


def wipe_log(tmp_path, *overrides):
    result = run(load(WIPE, [SHORT, *overrides]), results=tmp_path, log_process=False)
    assert result.outcome.status == "completed", result.outcome.message
    log = result.log
    phases = np.array(log.strings("/force", "phase"))
    wipe = phases == "wipe"
    t = log.column("/force", "t")[wipe]
    return log, wipe, t - t[0]


def test_a_ramp_reference_is_tracked_with_the_force_loops_lag(tmp_path):
    """(4.14) driven by f_ref = f0 + r t settles to f = f_ref − r (δ1 + δ2): with
    r = 0.2 N/s, δ1 = 0.03 s, δ2 = Ts = 0.004 s, a lag of 6.8 mN (wipe_circle's K = K_amb)."""
    log, wipe, t = wipe_log(
        tmp_path, "phases.wipe.force.reference={ramp: {start: 2, end: 4, duration: 10, at: 2}}"
    )
    f = log.column("/force", "measured")[wipe]
    ref = log.column("/force", "reference")[wipe]
    np.testing.assert_allclose(ref, 2 + 0.2 * np.clip(t - 2, 0, 10), atol=1e-9)
    ramping = (t > 3) & (t < 11.5)  # after the loop's transient (5 δ1), before the end
    lag = ref[ramping] - f[ramping]
    assert np.mean(lag) == pytest.approx(0.2 * (0.03 + 0.004), rel=0.05)
    settled = t > 13
    assert np.max(np.abs(f[settled] - 4.0)) < 1e-3


def test_a_table_reference_is_tracked_as_the_loops_transfer_function_says(tmp_path):
    """A table over time, up and down again (slopes 0, +0.2, −0.2 N/s), against (4.29)
    driven by the same reference: F(z) = (z + 1) / Φ'(z) with G = δ1/Ts = 7.5, R = 1, the
    closed loop's own response computed here from its polynomials; after the contact's
    transient (1 s) the run's force is F's output to 1 mN, and it lags the rising part
    and leads the falling one by r (δ1 + δ2) = 6.8 mN."""
    table = "{table: {points: [[0, 2], [2, 2], [7, 3], [12, 2]]}}"
    log, wipe, t = wipe_log(tmp_path, f"phases.wipe.force.reference={table}")
    f = log.column("/force", "measured")[wipe]
    ref = log.column("/force", "reference")[wipe]
    np.testing.assert_allclose(ref, np.interp(t, [0, 2, 7, 12], [2, 2, 3, 2]), atol=1e-9)
    G, R = 0.03 / 0.004, 1.0
    den = np.array([2 * G * R, 2 * R - 2 * G * R + 1, 1 - 2 * R])  # Φ' of (4.29)
    num = np.array([0.0, 1.0, 1.0])  # z + 1
    expected = np.zeros_like(ref)
    for k in range(ref.size):  # den[0] y[k] = Σ num[i] u[k−i] − Σ_{i≥1} den[i] y[k−i]
        acc = sum(num[i] * ref[k - i] for i in range(3) if k - i >= 0)
        acc -= sum(den[i] * expected[k - i] for i in range(1, 3) if k - i >= 0)
        expected[k] = acc / den[0]
    after = t > 1.0
    assert np.max(np.abs(f[after] - expected[after])) < 1e-3
    rising, falling = (t > 3) & (t < 6.8), (t > 8) & (t < 11.8)
    assert np.mean(ref[rising] - f[rising]) == pytest.approx(0.2 * 0.034, rel=0.05)
    assert np.mean(f[falling] - ref[falling]) == pytest.approx(0.2 * 0.034, rel=0.05)


def test_bounds_that_follow_s_are_logged_at_every_cycle(tmp_path):
    table = "{table: {of: s, points: [[0, 4], [1, 6]]}}"
    log, wipe, _ = wipe_log(tmp_path, f"phases.wipe.force_bounds.upper={table}")
    s = np.interp(log.column("/force", "t"), log.column("/path", "t"), log.column("/path", "s"))
    upper = log.column("/force", "upper")[wipe]
    np.testing.assert_allclose(upper, 4 + 2 * np.clip(s[wipe], 0, 1), atol=1e-9)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (
            "{table: {points: [[0, 1], [1, 2], [1, 3]]}}",
            "x = 1 after x = 1: the abscissae must increase strictly",
        ),
        ("{ramp: {start: 1, end: 2, duration: 1}, table: {points: [[0, 1], [1, 2]]}}", "one of"),
        ("{ramp: {start: 1, end: 2, duration: 0}}", "duration"),
    ],
)
def test_a_bad_profile_is_a_located_error(value: str, message: str):
    with pytest.raises(SpecError, match=r"wipe_circle\.yaml:") as error:
        load(WIPE, [f"phases.wipe.force.reference={value}"])
    assert message in str(error.value)


def test_bounds_whose_profiles_cross_are_refused():
    upper = "{ramp: {start: 5, end: 0.5, duration: 2}}"  # falls below the lower 1 N
    with pytest.raises(SpecError, match=r"lower = 1 N exceeds upper = 0\.5 N at 2"):
        load(WIPE, [f"phases.wipe.force_bounds.upper={upper}"])


def test_the_terminal_table_says_where_a_profile_went(tmp_path):
    ramp = "phases.wipe.force.reference={ramp: {start: 2, end: 4, duration: 3}}"
    result = CliRunner().invoke(
        app, ["run", str(WIPE), "--set", SHORT, "--set", ramp, "--results", str(tmp_path),
              "--no-log-process", "-q"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "2→4 (1–5)" in result.output
    assert line_of(WIPE, "force:")  # the task file itself is unchanged
