"""The figures' envelope of a long curve: the same extremes, far fewer points."""

import numpy as np

from forcectl.report.plotting import envelope


def test_a_short_curve_is_drawn_whole():
    y = np.random.default_rng(0).standard_normal(400)
    np.testing.assert_array_equal(envelope(y.size, y, bins=100), np.arange(400))


def test_every_bin_keeps_its_ends_and_extremes():
    rng = np.random.default_rng(1)
    n, bins = 17_501, 1500
    y = np.cumsum(rng.standard_normal(n))
    y[9_000] = 1e3  # a one-sample spike must survive
    keep = envelope(n, y, bins)
    assert keep.size <= 4 * bins and np.all(np.diff(keep) > 0)
    assert {0, n - 1, 9_000} <= set(keep.tolist())
    k = -(-n // bins)
    for start in range(0, n, k):  # each bin's min and max, found independently
        chunk = y[start : start + k]
        assert start + int(np.argmin(chunk)) in keep
        assert start + int(np.argmax(chunk)) in keep
    assert y[keep].max() == y.max() and y[keep].min() == y.min()


def test_a_gap_stays_a_gap():
    y = np.linspace(0.0, 1.0, 20_000)
    y[5_000:8_000] = np.nan  # no samples there (a phase without the quantity)
    keep = envelope(y.size, y, bins=1000)
    inside = keep[(keep >= 5_000) & (keep < 8_000)]
    assert inside.size and np.isnan(y[inside]).all()  # the line breaks where the log has none
    assert np.isfinite(y[keep[keep < 5_000]]).all()
