"""The ``identification.*`` metrics of a baseline with ``identify_friction``: the friction
model (6.11) fitted (6.12) to the run's log, against the true friction the simulator used.

The fit is the one ``forcectl identify-friction`` makes (``identify.workflow``); its
report goes beside the check's runs. Relative errors are against the true parameters;
``max_abs_z`` divides each error by the parameter's standard error, so it says whether the
fit is as good as the torque noise allows whatever the excitation of each parameter.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from forcectl.estimation.friction import PARAMETERS, load_friction
from forcectl.identify.document import write_identification
from forcectl.identify.workflow import identify_log


def identification_metrics(
    log: Path, truth_file: Path, excited_below: float, out_dir: Path
) -> dict[str, Any]:
    """Fit the friction to ``log``, write the identification report into ``out_dir``
    (made here) and compare with ``truth_file``. A parameter is *excited* when its
    standard error is below ``excited_below`` of its value."""
    ident = identify_log(log)
    out_dir.mkdir(parents=True)
    write_identification(ident, out_dir, None)
    fit = ident.fit
    joints = list(fit.model.joints)
    truth = load_friction(truth_file).for_joints(joints).theta
    theta = fit.model.theta
    rel = np.abs(theta - truth) / np.abs(truth)
    z = np.abs(theta - truth) / fit.std_error
    excited = fit.std_error / np.abs(theta) < excited_below
    return {
        "parameters": int(theta.size),
        "excited": int(excited.sum()),
        "excited_max_rel_error": float(rel[excited].max()) if excited.any() else float("nan"),
        "max_rel_error": float(rel.max()),
        "max_abs_z": float(z.max()),
        "two_sigma_min": float(np.min(fit.two_sigma)),
        "two_sigma_max": float(np.max(fit.two_sigma)),
        "deadzone_weighted": float(fit.deadzone),
        "joints": {
            name: {
                **{p: float(theta[i, k]) for k, p in enumerate(PARAMETERS)},
                **{f"{p}_rel_error": float(rel[i, k]) for k, p in enumerate(PARAMETERS)},
                "two_sigma": float(fit.two_sigma[i]),
            }
            for i, name in enumerate(joints)
        },
    }
