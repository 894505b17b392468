"""Force metrics of one phase (``force_metrics``) on synthetic signals with known answers.

Stated behaviour (``forcectl/report/metrics.py``): the settling band is 2 % of the reference but
at least 0.02 N; the settling time is the time, from the phase start, of the first sample after
the last one outside the band (0 when no sample is outside, NaN when the last sample is outside);
the first 1 s of a phase is its transient, excluded from the steady-state figures.

The sample period is 2⁻⁸ s so that every sample time, and its distance from the phase start,
is exact in binary floating point: the expected values below are then exact sample times.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from forcectl.report.metrics import force_metrics

DT = 2.0**-8
"""Sample period [s] (exact in binary)."""
T0 = 5.0
"""Phase start [s]: metrics are measured from here, not from the start of the run."""
NAN = np.nan


def grid(duration: float) -> np.ndarray:
    """Sample times [s] of a phase starting at ``T0``."""
    return T0 + DT * np.arange(round(duration / DT) + 1)


def metrics(t: np.ndarray, f: np.ndarray, ref: float = NAN, lo: float = NAN, hi: float = NAN):
    full = np.full_like(t, 1.0)
    return force_metrics(t, f, ref * full, lo * full, hi * full)


def first_order(t: np.ndarray, f_ref: float, tau: float) -> np.ndarray:
    """f = f_ref (1 − e^{−(t − T0)/τ}) [N]: the error is f_ref e^{−(t − T0)/τ}."""
    return f_ref * (1.0 - np.exp(-(t - T0) / tau))


def first_sample_at_or_after(t_rel: float) -> float:
    """The sample time [s from T0] that a continuous crossing at ``t_rel`` is quantised to."""
    return math.ceil(t_rel / DT) * DT


@pytest.mark.parametrize("tau", [0.05, 0.1, 0.3])
def test_first_order_response_settles_at_tau_ln_50(tau: float) -> None:
    """|f − f_ref| = f_ref e^{−t/τ} ≤ 2 % f_ref from t = τ ln 50 on (10 N: band 0.2 N > 0.02 N)."""
    t = grid(3.0)
    m = metrics(t, first_order(t, 10.0, tau), ref=10.0)
    crossing = tau * math.log(50.0)
    assert crossing % DT != 0.0  # the crossing falls between samples, so quantising is visible
    assert m["settling_time"] == first_sample_at_or_after(crossing)
    assert crossing <= m["settling_time"] < crossing + DT


def test_band_is_at_least_0_02_n_for_small_references() -> None:
    """0.5 N: 2 % is 0.01 N, so the 0.02 N floor applies and settling is at τ ln(0.5 / 0.02)."""
    tau = 0.1
    t = grid(3.0)
    m = metrics(t, first_order(t, 0.5, tau), ref=0.5)
    assert m["settling_time"] == first_sample_at_or_after(tau * math.log(25.0))
    # with a 0.01 N band it would have been τ ln 50, about 0.07 s later
    assert m["settling_time"] < tau * math.log(50.0) - 0.05


@pytest.mark.parametrize(("offset", "settled"), [(0.019, True), (0.021, False)])
def test_band_is_two_percent_of_the_reference(offset: float, settled: bool) -> None:
    """A constant relative error of 1.9 % is always inside (0 s), 2.1 % never settles (NaN)."""
    t = grid(2.0)
    m = metrics(t, np.full_like(t, 20.0 * (1.0 + offset)), ref=20.0)
    if settled:
        assert m["settling_time"] == 0.0
    else:
        assert math.isnan(m["settling_time"])


def test_signal_that_leaves_the_band_again_settles_after_the_last_excursion() -> None:
    """Settling is after the *last* sample outside the band, not the first entry into it."""
    t = grid(3.0)
    f = first_order(t, 10.0, 0.05)
    late = round(1.5 / DT)
    f[late : late + 3] = 11.0  # three samples 1 N above the reference, from 1.5 s
    m = metrics(t, f, ref=10.0)
    assert m["settling_time"] == 1.5 + 3 * DT


def test_signal_outside_at_the_end_never_settles() -> None:
    """A response that is still rising at the end of the phase (τ = 1 s over 2 s) gives NaN."""
    t = grid(2.0)
    m = metrics(t, first_order(t, 10.0, 1.0), ref=10.0)
    assert math.isnan(m["settling_time"])


def test_error_statistics_by_hand() -> None:
    """Reference 10 N, signal 10 N ± 1 N alternately after a 1 s transient at 14 N.

    Transient: 256 samples with error 4 N; steady: the other 257 (t − T0 ≥ 1 s, the sample at
    exactly 1 s included) with |error| 1 N.
    """
    t = grid(3.0)
    steady = t - T0 >= 1.0
    n_tr, n_st = int(np.count_nonzero(~steady)), int(np.count_nonzero(steady))
    assert (n_tr, n_st) == (256, 513)
    f = np.where(steady, 10.0 + np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0), 14.0)
    m = metrics(t, f, ref=10.0)
    assert m["reference"] == 10.0
    assert m["peak"] == 14.0
    assert m["error_max"] == pytest.approx(4.0)
    assert m["error_rms"] == pytest.approx(math.sqrt((n_tr * 16.0 + n_st * 1.0) / t.size))
    assert m["steady_mean_abs_error"] == pytest.approx(1.0)
    # 513 steady samples starting at index 256 (even): 257 at +1 N and 256 at −1 N
    assert m["steady_mean"] == pytest.approx(10.0 + 1.0 / 513)
    assert m["mean"] == pytest.approx((256 * 14.0 + 257 * 11.0 + 256 * 9.0) / t.size)
    assert math.isnan(m["settling_time"])  # the last sample is 1 N off, outside the 0.2 N band


def test_transient_is_one_second_from_the_phase_start() -> None:
    """The steady mean ignores exactly the first second of the phase, not of the run."""
    t = grid(2.0)
    f = np.where(t - T0 < 1.0, 100.0, 3.0)
    m = metrics(t, f)
    assert m["steady_mean"] == 3.0
    assert m["peak"] == 100.0


def test_bounds_metrics_count_the_steady_samples_inside() -> None:
    """Bounds [4, 6] N; after the transient, one sample in four at 7 N, the others at 5 N."""
    t = grid(2.0)
    steady = t - T0 >= 1.0
    k = np.arange(t.size)
    f = np.where(steady, np.where(k % 4 == 0, 7.0, 5.0), 0.0)  # transient far outside
    m = metrics(t, f, lo=4.0, hi=6.0)
    outside = np.count_nonzero(steady & (k % 4 == 0))
    assert m["lower"] == 4.0 and m["upper"] == 6.0
    assert m["steady_within_bounds"] == pytest.approx(1.0 - outside / np.count_nonzero(steady))
    assert 0.74 < m["steady_within_bounds"] < 0.76
    assert m["steady_min"] == 5.0
    assert m["steady_max"] == 7.0
    assert "settling_time" not in m  # no reference: no reference metrics


def test_bounds_touching_within_a_micronewton_count_as_inside() -> None:
    t = grid(2.0)
    m = metrics(t, np.full_like(t, 6.0 + 5e-7), lo=4.0, hi=6.0)
    assert m["steady_within_bounds"] == 1.0


def test_short_phase_has_no_steady_state() -> None:
    """A phase shorter than the 1 s transient: steady figures are NaN, the others are not."""
    t = grid(0.5)
    m = metrics(t, np.full_like(t, 10.0), ref=10.0, lo=9.0, hi=11.0)
    assert m["settling_time"] == 0.0
    assert m["mean"] == 10.0
    for key in ("steady_mean", "steady_mean_abs_error", "steady_within_bounds", "steady_min"):
        assert math.isnan(m[key]), key


def test_no_reference_and_no_bounds_give_only_peak_and_means() -> None:
    t = grid(2.0)
    m = metrics(t, np.linspace(0.0, 8.0, t.size))
    assert set(m) == {"peak", "mean", "steady_mean"}
    assert m["peak"] == 8.0
    assert m["mean"] == pytest.approx(4.0)
