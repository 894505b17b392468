"""The Foxglove layout a run writes: every message path it plots is a field the log has."""

from __future__ import annotations

import json

import numpy as np
import pytest

from forcectl.api import load, run
from forcectl.recording.foxglove import FILE
from tests.locations import TASKS


@pytest.mark.slow
def test_the_layout_plots_fields_the_log_has(tmp_path):
    result = run(
        load(TASKS / "wipe_circle.yaml", ["phases.wipe.path.circle.turns=0.02"]), results=tmp_path
    )
    layout = json.loads((result.out_dir / FILE).read_text())
    panels = layout["configById"]
    assert set(panels) == {"Plot!force", "Plot!path_error", "Plot!path_speed", "Plot!compute"}
    for panel in panels.values():
        for path in panel["paths"]:
            topic, _, fieldname = path["value"].rpartition(".")
            values = result.log.column(topic, fieldname)
            assert values.size and np.isfinite(values).any(), path["value"]

    # the mosaic tree names every panel once
    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node["first"]) + leaves(node["second"])

    assert sorted(leaves(layout["layout"])) == sorted(panels)
