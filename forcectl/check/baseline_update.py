"""``forcectl check --update``: new stored values written into a baseline file's text.

Only the scalar after each ``value:`` is replaced (or a ``value:`` inserted where a metric
has a tolerance but no value yet); tolerances, bounds, comments and layout are kept as
they were, because the file is edited as text at the positions the YAML parser reports.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from forcectl.errors import ForcectlError


def format_value(value: float, allowed: float) -> str:
    """``value`` with the fewest significant digits (at least 4) whose rounding stays
    below 1 % of the tolerance ``allowed``; always a YAML float (``1.0e-08``, not
    ``1e-08``, which PyYAML reads as a string), an integer as an integer."""
    if float(value).is_integer() and abs(value) < 1e15:
        return str(int(value))
    text = repr(float(value))
    for digits in range(4, 18):
        candidate = f"{value:.{digits}g}"
        if allowed > 0 and abs(float(candidate) - value) <= 0.01 * allowed:
            text = candidate
            break
    mantissa, _, exponent = text.partition("e")
    if "." not in mantissa:
        mantissa += ".0"
    if exponent:
        sign = "-" if exponent.startswith("-") else "+"
        return f"{mantissa}e{sign}{int(exponent.lstrip('+-')):02d}"
    return mantissa


def rewrite_values(
    path: Path, values: dict[str, str], section: tuple[str, ...] = ("metrics",)
) -> None:
    """Set ``<section>.<name>.value`` to the text ``values[name]`` in the file at ``path``
    (``section``: ``metrics``, or ``points.<label>`` of a sweep baseline)."""
    text = path.read_text(encoding="utf-8")
    root = yaml.compose(text, Loader=yaml.SafeLoader)
    metrics = root
    for key in section:
        metrics = _child(metrics, key)
    if not isinstance(metrics, yaml.MappingNode):
        raise ForcectlError(f"{path}: no {'.'.join(section)} mapping to update")
    edits: list[tuple[int, int, str]] = []  # (start, end, replacement) in characters
    for key, node in metrics.value:
        if key.value not in values:
            continue
        new = values[key.value]
        if not isinstance(node, yaml.MappingNode):
            raise ForcectlError(f"{path}:{key.start_mark.line + 1}: {key.value}: not a mapping")
        scalar = _child(node, "value")
        if scalar is not None:
            edits.append((scalar.start_mark.index, scalar.end_mark.index, new))
        elif node.flow_style:  # {rel: 0.05} -> {value: 1.0, rel: 0.05}
            start = node.start_mark.index + 1
            edits.append((start, start, f"value: {new}, " if node.value else f"value: {new}"))
        else:  # a block mapping: a first line "value: …" at the indentation of its keys
            first = node.value[0][0].start_mark
            edits.append((first.index, first.index, f"value: {new}\n" + " " * first.column))
    for start, end, new in sorted(edits, reverse=True):
        text = text[:start] + new + text[end:]
    path.write_text(text, encoding="utf-8")


def _child(node: yaml.Node | None, key: str) -> yaml.Node | None:
    if not isinstance(node, yaml.MappingNode):
        return None
    for k, v in node.value:
        if isinstance(k, yaml.ScalarNode) and k.value == key:
            return v
    return None
