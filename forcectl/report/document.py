"""One document builder for every command's ``report.md`` and JSON file.

``Document`` is the only place that knows Markdown; ``fmt``, ``fmt_us`` and ``clean_json``
are the only number and JSON formatters. A run's own report is ``report.run_report``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any


def fmt(value: Any, scale: float = 1.0, digits: int = 3) -> str:
    """``value · scale`` to ``digits`` significant digits; "–" when there is none (None, NaN)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return f"{value * scale:.{digits}g}"


def fmt_us(seconds: float | None) -> str:
    """A time in whole microseconds; "–" when there is none."""
    if seconds is None or not math.isfinite(seconds):
        return "–"
    return f"{seconds * 1e6:.0f}"


def clean_json(obj: Any) -> Any:
    """NaN and ±inf -> None, so the JSON files are strict JSON."""
    if isinstance(obj, float):
        return None if math.isnan(obj) or math.isinf(obj) else obj
    if isinstance(obj, dict):
        return {k: clean_json(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [clean_json(v) for v in obj]
    return obj


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[str]]) -> list[str]:
    """The lines of a Markdown table; a ``|`` inside a cell (``|e|``) is escaped."""

    def line(cells: Sequence[str]) -> str:
        return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"

    return [line(header), "|" + "---|" * len(header), *(line(r) for r in rows)]


Bullet = str | tuple[str, Sequence[str]]
"""A list item: one line, or a line with its sub-items."""


class Document:
    """A ``report.md`` built block by block, in reading order, and written together with
    the command's JSON file. Blocks are separated by one blank line."""

    def __init__(self, title: str) -> None:
        self.title = title
        self._blocks: list[list[str]] = [[f"# {title}"]]

    def section(self, heading: str, level: int = 2) -> None:
        """A heading: ``level`` 2 for a section, 3 for a subsection."""
        self._blocks.append([f"{'#' * level} {heading}"])

    def bullets(self, items: Iterable[Bullet]) -> None:
        """A list; nothing when ``items`` is empty."""
        lines = []
        for item in items:
            text, sub = (item, ()) if isinstance(item, str) else item
            lines += [f"- {text}", *(f"  - {s}" for s in sub)]
        if lines:
            self._blocks.append(lines)

    def paragraph(self, text: str) -> None:
        """Running text (Markdown inline markup allowed)."""
        self._blocks.append([text])

    def table(self, header: Sequence[str], rows: Iterable[Sequence[str]]) -> None:
        self._blocks.append(markdown_table(header, rows))

    def figure(self, file: str, caption: str) -> None:
        """An image in the output folder, with its caption in italics under it."""
        alt = Path(file).stem.replace("_", " ")
        self._blocks += [[f"![{alt}]({file})"], [f"*{caption}*"]]

    def markdown(self) -> str:
        return "\n\n".join("\n".join(block) for block in self._blocks) + "\n"

    def write(self, out_dir: Path, json_name: str, data: Any) -> None:
        """Write ``out_dir/json_name`` (``data`` as strict JSON) and ``out_dir/report.md``."""
        (out_dir / json_name).write_text(json.dumps(clean_json(data), indent=2) + "\n")
        (out_dir / "report.md").write_text(self.markdown())
