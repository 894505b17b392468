"""A Foxglove layout for a run folder: import it (Layouts → Import) with the log open, and
the force with its reference and bounds, the path error, ṡ and the compute time are
plotted with no set-up. Panel ids and message paths follow Foxglove's layout files
(``configById`` of ``Plot!<id>`` panels, message paths ``/topic.field``, and a mosaic
``layout`` tree)."""

from __future__ import annotations

from typing import Any

PLOTS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    (
        "force",
        "normal force [N]",
        ("/force.measured", "/force.true", "/force.reference", "/force.lower", "/force.upper"),
    ),
    ("path_error", "path error [m]", ("/tool.path_error",)),
    ("path_speed", "ṡ [unit of s / s]", ("/path.sd", "/path.sd_ref", "/path.sd_max")),
    (
        "compute",
        "compute time per cycle [s] (budget: the cycle time)",
        ("/solver.cycle_time", "/solver.solve_time"),
    ),
)
"""(panel id, title, message paths)."""
FILE = "foxglove-layout.json"


def _plot(title: str, paths: tuple[str, ...]) -> dict[str, Any]:
    return {
        "title": title,
        "paths": [{"value": p, "enabled": True, "timestampMethod": "receiveTime"} for p in paths],
        "showXAxisLabels": True,
        "showYAxisLabels": True,
        "showLegend": True,
        "legendDisplay": "floating",
        "isSynced": True,
        "xAxisVal": "timestamp",
    }


def layout() -> dict[str, Any]:
    """The four plots stacked, the force on top with twice the height."""
    ids = [f"Plot!{name}" for name, _, _ in PLOTS]
    tree: Any = ids[-1]
    for panel in reversed(ids[1:-1]):
        tree = {"first": panel, "second": tree, "direction": "column", "splitPercentage": 33}
    tree = {"first": ids[0], "second": tree, "direction": "column", "splitPercentage": 40}
    return {
        "configById": {f"Plot!{name}": _plot(title, paths) for name, title, paths in PLOTS},
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1},
        "layout": tree,
    }
