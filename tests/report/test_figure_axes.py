"""What the figures put on their axes: one unit for the path speed, units and the
thesis' symbols on a sweep's metric plots, log axes where values span decades."""

from __future__ import annotations

import json

import numpy as np
import pytest

from forcectl.recording.reader import RunLog
from forcectl.report.figures import compute_time_figure, cycle_bins, path_gain
from forcectl.series.figures import _spans_decades, metric_label, parameter_label


def test_the_speed_along_a_path_is_G_times_sd() -> None:
    """|G| = r·k on a circle g(s) = c + r [cos ks, sin ks] (5.16–5.17), 1 on a segment."""
    phases = [
        {"name": "approach", "path": {"segment": {"by": [0.05, 0, 0]}}},
        {"name": "wipe", "path": {"circle": {"radius": 0.05, "k": 2.0}}},
    ]
    rows = [{"t": 0.0, "phase": "approach"}, {"t": 1.0, "phase": "wipe"}]
    config = {"resolved": json.dumps({"phases": phases})}
    gain = path_gain(RunLog({"/path": rows}, {"config": config}))
    s = 0.3  # |dg/ds| by finite differences of the circle itself
    g = lambda s: 0.05 * np.array([np.cos(2 * s), np.sin(2 * s)])  # noqa: E731
    numeric = np.linalg.norm(g(s + 1e-7) - g(s - 1e-7)) / 2e-7
    np.testing.assert_allclose(gain, [1.0, numeric], rtol=1e-7)


@pytest.mark.parametrize(
    ("key", "label"),
    [
        ("phases.wipe.force.steady_mean_abs_error", "steady mean abs error [N]"),
        ("phases.wipe.path_error_max_mm", "path error max mm [mm]"),
        ("compute_time_us.cycle.p99", "p99 [µs]"),
        ("limits.velocity_min_margin", "velocity min margin [rad/s]"),
        ("contact_peak", "contact peak [N]"),
    ],
)
def test_a_metric_is_labelled_with_its_unit(key: str, label: str) -> None:
    assert metric_label(key) == label


def test_a_swept_key_reads_as_the_thesis_writes_it() -> None:
    assert parameter_label("phases.wipe.force.delta1") == "δ1 [s]\n(phases.wipe.force.delta1)"
    assert parameter_label("phases.wipe.path.circle.unknown") == "phases.wipe.path.circle.unknown"


def test_values_a_decade_apart_go_on_a_log_axis() -> None:
    assert _spans_decades([0.03, 0.1, 0.3])
    assert not _spans_decades([1, 2, 3]) and not _spans_decades([0, 1, 100])


def test_compute_time_outliers_do_not_flatten_the_histogram() -> None:
    """A cycle 100 times the median (a preempted one) beside 999 ordinary cycles: on log
    bins the bulk spreads over many bins (on 60 linear bins up to 12 ms it was one)."""
    rng = np.random.default_rng(0)
    cycle = np.concatenate([rng.uniform(90.0, 130.0, 999), [12e3]])  # [µs]
    counts, _ = np.histogram(cycle, bins=cycle_bins(cycle, 4000.0))
    assert np.count_nonzero(counts) >= 5 and counts.sum() == cycle.size
    linear, _ = np.histogram(cycle, bins=60)
    assert np.count_nonzero(linear) == 2  # what the figure drew before


def test_the_compute_time_figure_is_drawn(tmp_path) -> None:
    rows = [
        {"t": 0.004 * i, "phase": "wipe", "cycle_time": c, "model_time": c / 4,
         "constraints_time": c / 2, "solve_time": c / 4}
        for i, c in enumerate([1e-4] * 50 + [1.2e-2])
    ]  # fmt: skip
    compute_time_figure(RunLog({"/solver": rows}), tmp_path / "c.png", 0.004)
    assert (tmp_path / "c.png").stat().st_size > 1000
