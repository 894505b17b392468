"""Run every shipped task and keep its summary.json; or compare two such folders.

For refactors that must not change behaviour: run it before and after, then compare.
Compute times (the machine is noisy) and the commit are left out of the comparison;
everything else, events and warnings included, must be identical. Prints figures, asserts nothing.

    python benchmarks/summaries.py run /tmp/before     # every tasks/*.yaml, full length
    python benchmarks/summaries.py compare /tmp/before /tmp/after
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
IGNORED = {"compute_time_us", "cycle_budget", "commit"}
"""Compute times (the machine is noisy: also the cycle budget among the checks) and the
commit the run was made at."""


def run_all(out: Path) -> None:
    from forcectl.api import load, run

    out.mkdir(parents=True, exist_ok=True)
    for path in sorted((ROOT / "tasks").glob("*.yaml")):
        with tempfile.TemporaryDirectory() as tmp:
            result = run(load(path), results=tmp)
            shutil.copy(result.out_dir / "summary.json", out / f"{path.stem}.json")
        print(f"{path.stem}: {result.outcome.status}", flush=True)


def differences(old: Any, new: Any, where: str, out: list[str]) -> None:
    if isinstance(old, dict) and isinstance(new, dict):
        for key in sorted(set(old) | set(new)):
            if key in IGNORED:
                continue
            if key not in old or key not in new:
                out.append(f"{where}.{key}: only in the {'new' if key in new else 'old'} one")
            else:
                differences(old[key], new[key], f"{where}.{key}", out)
    elif isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new, strict=True)):
            differences(a, b, f"{where}[{i}]", out)
    elif old != new:
        out.append(f"{where}: {old!r} -> {new!r}")


def compare(before: Path, after: Path) -> None:
    for path in sorted(before.glob("*.json")):
        other = after / path.name
        if not other.is_file():
            print(f"{path.stem}: missing in {after}")
            continue
        out: list[str] = []
        differences(json.loads(path.read_text()), json.loads(other.read_text()), path.stem, out)
        print(f"{path.stem}: " + ("identical" if not out else f"{len(out)} differences"))
        for line in out[:20]:
            print(f"    {line}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("run").add_argument("out", type=Path)
    cmp = sub.add_parser("compare")
    cmp.add_argument("before", type=Path)
    cmp.add_argument("after", type=Path)
    args = parser.parse_args()
    if args.command == "run":
        run_all(args.out)
    else:
        compare(args.before, args.after)


if __name__ == "__main__":
    main()
