from pathlib import Path

TASKS = Path(__file__).resolve().parents[2] / "tasks"
