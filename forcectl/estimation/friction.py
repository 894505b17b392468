"""Joint friction (6.11): asymmetric viscous + Coulomb, linear inside a small band.

Per joint, with the band half-width ``b`` (0.01 rad/s in the thesis)::

    fr(q̇) = d_p q̇ + tc_p              q̇ >  b
    fr(q̇) = d_n q̇ − tc_n              q̇ < −b
    fr(q̇) = the line between the two   |q̇| <= b   (continuous at ±b)

The model is linear in its parameters ``θ = (d_p, tc_p, d_n, tc_n)``: ``fr = φ(q̇)·θ``
with the regressor ``φ`` of (6.12), which is what identification fits by least squares.
Friction files (``robots/<robot>_friction.yaml``) hold the parameters per joint name.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from forcectl import _kernels
from forcectl.errors import SpecError
from forcectl.types import Matrix, Vector

BAND = 0.01
"""Half-width of the linear band around q̇ = 0 [rad/s] (6.11)."""

PARAMETERS = ("d_p", "tc_p", "d_n", "tc_n")
"""Per joint: viscous [N·m·s/rad] and Coulomb [N·m], for positive and negative q̇."""


def regressor(qd: Vector, band: float = BAND) -> Matrix:
    """φ(q̇) of (6.12), one row per sample: ``fr = φ θ`` with θ = (d_p, tc_p, d_n, tc_n).

    Inside the band the row is the blend ``w φ(+b) + (1 − w) φ(−b)``, w = (q̇ + b) / 2b,
    which for b = 0.01 is the thesis' ``(q̇/2 + 1/200, q̇/0.02 + 1/2, q̇/2 − 1/200,
    q̇/0.02 − 1/2)``.
    """
    qd = np.asarray(qd, dtype=float)
    phi = np.zeros((*qd.shape, 4))
    pos, neg = qd > band, qd < -band
    mid = ~(pos | neg)
    phi[pos, 0], phi[pos, 1] = qd[pos], 1.0
    phi[neg, 2], phi[neg, 3] = qd[neg], -1.0
    w = (qd[mid] + band) / (2.0 * band)
    phi[mid, 0] = w * band
    phi[mid, 1] = w
    phi[mid, 2] = (1.0 - w) * -band
    phi[mid, 3] = -(1.0 - w)
    return phi


@dataclass(frozen=True)
class FrictionModel:
    """Friction of every joint: ``theta[i] = (d_p, tc_p, d_n, tc_n)`` for ``joints[i]``."""

    joints: tuple[str, ...]
    theta: Matrix
    band: float = BAND
    two_sigma: Vector | None = None
    """Per joint, 2σ of the identification error (6.13) [fraction of τ_max], if known."""

    def __post_init__(self) -> None:
        theta = np.asarray(self.theta, dtype=float).reshape(len(self.joints), 4)
        object.__setattr__(self, "theta", theta)
        if self.two_sigma is not None:
            two_sigma = np.asarray(self.two_sigma, dtype=float).reshape(len(self.joints))
            object.__setattr__(self, "two_sigma", two_sigma)
        if not self.band > 0:
            raise ValueError(f"FrictionModel: band must be > 0, got {self.band}")

    def torque(self, qd: Vector) -> Vector:
        """fr(q̇) per joint [N·m] (6.11); ``qd`` in ``joints`` order. Compiled
        (``cpp/kernels/estimation.hpp``): the regressor's masks in numpy were costly, and
        the simulated sensor and the observer each call it every cycle."""
        out = np.empty(len(self.joints))
        _kernels.friction_torque(np.asarray(qd, dtype=float), self.theta, self.band, out)
        return out

    def for_joints(self, names: list[str]) -> FrictionModel:
        """The same model in another joint order; joints it does not name get no friction."""
        index = {name: i for i, name in enumerate(self.joints)}
        theta = np.array([self.theta[index[n]] if n in index else np.zeros(4) for n in names])
        two_sigma = None
        if self.two_sigma is not None:
            two_sigma = np.array([self.two_sigma[index[n]] if n in index else 0.0 for n in names])
        return FrictionModel(tuple(names), theta, self.band, two_sigma)


def load_friction(path: Path) -> FrictionModel:
    """Read a friction file: ``band`` and ``joints: {name: {d_p, tc_p, d_n, tc_n}}``, each
    joint optionally with ``two_sigma`` (6.13, as a fraction), which the observer's
    deadzone (6.16) uses."""
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise SpecError(f"{path}: cannot read the friction file ({exc})") from None
    if not isinstance(data, dict) or not isinstance(data.get("joints"), dict):
        raise SpecError(
            f"{path}: a friction file needs 'joints: {{name: {{d_p, tc_p, d_n, tc_n}}}}'"
        )
    names, rows, sigmas = [], [], []
    for name, entry in data["joints"].items():
        keys = set(entry) if isinstance(entry, dict) else set()
        if not isinstance(entry, dict) or not set(PARAMETERS) <= keys <= {*PARAMETERS, "two_sigma"}:
            raise SpecError(
                f"{path}: joints.{name}: expected exactly {', '.join(PARAMETERS)} "
                f"(and optionally two_sigma)"
            )
        values = [entry[p] for p in PARAMETERS] + [entry.get("two_sigma", 0.0)]
        if not all(isinstance(v, int | float) and np.isfinite(v) for v in values):
            raise SpecError(f"{path}: joints.{name}: parameters must be finite numbers")
        names.append(str(name))
        rows.append([float(v) for v in values[:4]])
        sigmas.append(entry.get("two_sigma"))
    band = data.get("band", BAND)
    if not isinstance(band, int | float) or not band > 0:
        raise SpecError(f"{path}: band must be a positive number [rad/s], got {band!r}")
    two_sigma = None
    if any(v is not None for v in sigmas):
        if any(v is None for v in sigmas):
            raise SpecError(f"{path}: two_sigma must be given for every joint or for none")
        two_sigma = np.array(sigmas, dtype=float)
    return FrictionModel(tuple(names), np.array(rows), float(band), two_sigma)


def save_friction(model: FrictionModel, path: Path, header: str = "") -> None:
    """Write ``model`` as a friction file (the format ``load_friction`` reads)."""
    joints: dict[str, dict[str, float]] = {
        name: {p: float(v) for p, v in zip(PARAMETERS, row, strict=True)}
        for name, row in zip(model.joints, model.theta, strict=True)
    }
    if model.two_sigma is not None:
        for name, value in zip(model.joints, model.two_sigma, strict=True):
            joints[name]["two_sigma"] = float(value)
    text = "".join(f"# {line}\n" for line in header.splitlines())
    text += yaml.safe_dump({"band": model.band, "joints": joints}, sort_keys=False)
    path.write_text(text)
