"""The installed ``forcectl`` script, run as a user runs it (real exit codes and stderr)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

FORCECTL = Path(sys.executable).parent / "forcectl"
if not FORCECTL.exists():  # pragma: no cover - tests run from the project venv
    FORCECTL = Path("/work/venv/bin/forcectl")


def forcectl(
    *args: str, cwd: Path | None = None, timeout: float = 60
) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "NO_COLOR": "1"}
    return subprocess.run(
        [str(FORCECTL), *args], capture_output=True, text=True, timeout=timeout, cwd=cwd, env=env
    )
