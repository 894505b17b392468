"""JUnit XML, the report format CI systems read: one test suite per group, one test case
per check, a ``<failure>`` with the numbers for each one that failed."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class JUnitCase:
    suite: str
    name: str
    failure: str | None = None
    """One line saying what failed, with the numbers; None when the case passed."""
    detail: str = ""
    """The failure's longer text (the element's body)."""


def junit_xml(title: str, cases: Sequence[JUnitCase], times: dict[str, float]) -> str:
    """The document: suites in the order their first case comes, ``times`` [s] per suite."""
    suites: dict[str, list[JUnitCase]] = {}
    for case in cases:
        suites.setdefault(case.suite, []).append(case)
    failures = sum(case.failure is not None for case in cases)
    root = ET.Element(
        "testsuites",
        name=title,
        tests=str(len(cases)),
        failures=str(failures),
        errors="0",
        time=f"{sum(times.values()):.3f}",
    )
    for name, members in suites.items():
        suite = ET.SubElement(
            root,
            "testsuite",
            name=name,
            tests=str(len(members)),
            failures=str(sum(c.failure is not None for c in members)),
            errors="0",
            skipped="0",
            time=f"{times.get(name, 0.0):.3f}",
        )
        for case in members:
            element = ET.SubElement(
                suite, "testcase", classname=f"{title}.{name}", name=case.name, time="0"
            )
            if case.failure is not None:
                failure = ET.SubElement(element, "failure", message=case.failure, type="regression")
                failure.text = case.detail or case.failure
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_junit(
    path: Path, title: str, cases: Sequence[JUnitCase], times: dict[str, float]
) -> None:
    path.write_text(junit_xml(title, cases, times), encoding="utf-8")
