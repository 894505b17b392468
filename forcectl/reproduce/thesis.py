"""What the thesis prints that the reproduction compares with (facts, cited by table and
equation; the thesis' own robot is the ABB FRIDA, ours the simulated Baxter)."""

from __future__ import annotations

import numpy as np

TABLE_7_1 = np.array(
    [
        [6.1866, 0.8836, 1.1831, 1.4956, 2.1853],
        [4.5636, 1.0068, 0.2711, 1.5461, 1.9341],
        [5.3296, 0.5000, 1.1824, 0.6275, 0.2882],
        [3.7623, 0.6551, 0.3625, 0.4895, 0.9251],
        [5.5676, 0.0765, 0.2828, 0.0662, 0.3848],
        [5.4584, 0.0528, 0.2544, 0.0656, 0.2443],
        [4.4474, 0.0609, 0.2756, 0.0491, 0.3649],
    ]
)
"""Table 7.1: per FRIDA joint q1…q7, 2σ [%] of (6.13), d_p [N·m·s/rad], tc_p [N·m],
d_n [N·m·s/rad], tc_n [N·m] of (6.11)."""

PRINTED_DEADZONE = 5.6442
"""The weighted deadzone (7.2) as printed [%]; Table 7.1's own 2σ column gives 5.1023 %."""

DVL_ERROR_REDUCTION = 0.5
"""§8.3: the dynamic velocity limit cut the force error by about 50 %."""

DVL_PARAMETERS = {"sd_max": 0.1, "sdd_max": 0.5, "delta_s": 0.2, "alpha": 2.5, "filter": 0.01}
"""(8.9–8.13)."""

EXPERIMENT_DELTA1 = 0.583
"""δ1 of the experiments [s]: max_i q̇_max,i / q̈_max,i on FRIDA (ch. 7)."""
