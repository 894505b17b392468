"""The friction model against the thesis' own formula (6.11) and Table 7.1."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from forcectl.errors import SpecError
from forcectl.estimation.friction import (
    FrictionModel,
    load_friction,
    regressor,
    save_friction,
)
from forcectl.reproduce.thesis import TABLE_7_1  # 2σ [%], d_p, tc_p, d_n, tc_n of FRIDA
from tests.locations import ROBOTS


def thesis_6_11(qd: float, d_p: float, tc_p: float, d_n: float, tc_n: float) -> float:
    """(6.11) as printed, for the band ±0.01 rad/s."""
    if qd > 0.01:
        return d_p * qd + tc_p
    if qd < -0.01:
        return d_n * qd - tc_n
    return (
        (qd / 2 + 1 / 200) * d_p
        + (qd / 0.02 + 1 / 2) * tc_p
        + (qd / 2 - 1 / 200) * d_n
        + (qd / 0.02 - 1 / 2) * tc_n
    )


def test_torque_is_the_printed_formula_on_both_sides_and_in_the_band():
    model = FrictionModel(("j",), TABLE_7_1[:1, 1:])
    for qd in [-1.0, -0.0101, -0.01, -0.004, 0.0, 0.003, 0.01, 0.0100001, 0.7]:
        assert model.torque(np.array([qd]))[0] == pytest.approx(
            thesis_6_11(qd, *TABLE_7_1[0, 1:]), abs=1e-12
        )


def test_torque_of_many_joints_is_the_regressor_times_theta():
    """The compiled per-joint torque against the identification's regressor (6.12),
    every joint with its own parameters, in and out of the band."""
    rng = np.random.default_rng(7)
    theta = rng.uniform(0.1, 3.0, size=(14, 4))
    model = FrictionModel(tuple(f"j{i}" for i in range(14)), theta, band=0.02)
    for _ in range(20):
        qd = rng.uniform(-0.05, 0.05, size=14)
        expected = np.einsum("ij,ij->i", regressor(qd, 0.02), theta)
        np.testing.assert_allclose(model.torque(qd), expected, rtol=1e-12, atol=1e-12)


def test_continuous_at_the_band_edges():
    model = FrictionModel(("j",), TABLE_7_1[:1, 1:], band=0.02)
    for edge in (-0.02, 0.02):
        inside, outside = (
            model.torque(np.array([edge * (1 - 1e-9)])),
            model.torque(np.array([edge * (1 + 1e-9)])),
        )
        assert inside[0] == pytest.approx(outside[0], abs=1e-8)


def test_regressor_rows_are_those_of_6_12():
    phi = regressor(np.array([0.5, -0.5, 0.004]))
    np.testing.assert_allclose(phi[0], [0.5, 1, 0, 0])
    np.testing.assert_allclose(phi[1], [0, 0, -0.5, -1])
    np.testing.assert_allclose(
        phi[2], [0.004 / 2 + 1 / 200, 0.004 / 0.02 + 0.5, 0.004 / 2 - 1 / 200, 0.004 / 0.02 - 0.5]
    )


def test_baxter_true_friction_follows_table_7_1():
    model = load_friction(ROBOTS / "baxter_friction.yaml")
    assert len(model.joints) == 14
    for arm in ("left", "right"):
        for i, joint in enumerate(("s0", "s1", "e0", "e1", "w0", "w1", "w2")):
            row = model.theta[model.joints.index(f"{arm}_{joint}")]
            np.testing.assert_array_equal(row, TABLE_7_1[i, 1:])


def test_save_and_load_round_trip_and_reordering(tmp_path: Path):
    model = FrictionModel(("a", "b"), np.array([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]]), 0.02)
    save_friction(model, tmp_path / "f.yaml", header="identified from test data")
    back = load_friction(tmp_path / "f.yaml")
    assert back.joints == ("a", "b") and back.band == 0.02
    np.testing.assert_array_equal(back.theta, model.theta)
    assert (tmp_path / "f.yaml").read_text().startswith("# identified from test data")
    reordered = back.for_joints(["b", "c", "a"])
    np.testing.assert_array_equal(reordered.theta, [[5, 6, 7, 8], [0, 0, 0, 0], [1, 2, 3, 4]])


@pytest.mark.parametrize(
    ("text", "token"),
    [
        (
            "joints: {a: {d_p: 1, tc_p: 1, d_n: 1}}",
            "expected exactly d_p, tc_p, d_n, tc_n (and optionally two_sigma)",
        ),
        ("joints: {a: {d_p: .nan, tc_p: 1, d_n: 1, tc_n: 1}}", "finite numbers"),
        ("band: -1\njoints: {a: {d_p: 1, tc_p: 1, d_n: 1, tc_n: 1}}", "band must be"),
        ("[1, 2]", "needs 'joints"),
        ("joints: [", "cannot read"),
    ],
)
def test_bad_friction_files_say_what_is_wrong(text: str, token: str, tmp_path: Path):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(SpecError, match=None) as info:
        load_friction(path)
    assert token in str(info.value) and str(path) in str(info.value)
