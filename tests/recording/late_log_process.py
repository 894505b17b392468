"""A log process that starts reading a second late, as one still importing at a run's
start: ``python -m tests.recording.late_log_process`` (``test_process``)."""

from __future__ import annotations

import time

from forcectl.run import log_process

if __name__ == "__main__":
    time.sleep(1.0)
    log_process.main()
