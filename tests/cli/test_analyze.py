"""``forcectl analyze stability`` and the force-loop lines of ``forcectl validate``, through
the installed script (real exit codes, stdout and stderr)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

from tests.clirun import forcectl
from tests.locations import TASKS

FIGURES = ("roots_over_G.png", "roots_over_R.png", "stability_map.png", "bode_S.png")
FIGURES += ("responses.png",)


def force_constraints(task_file: Path) -> list[tuple[str, str, dict]]:
    """(phase, kind, parameters) of every force constraint of a task file, in file order:
    the items ``force`` and ``force_bounds`` of each phase's stack levels."""
    spec = yaml.safe_load(task_file.read_text())
    found = []
    for phase in spec["phases"]:
        for level in phase.get("stack") or []:
            for item in level:
                if isinstance(item, dict):
                    found += [
                        (phase["name"], kind, params)
                        for kind, params in item.items()
                        if kind in ("force", "force_bounds")
                    ]
    return found


def only_folder(results: Path) -> Path:
    folders = list(results.iterdir())
    assert len(folders) == 1, folders
    assert folders[0].name.startswith("stability-")
    return folders[0]


def test_given_g_1_r_1_is_reported_unstable_with_poles_minus_one_and_one_half(tmp_path):
    """(4.28) at G = 1: poles −1 and 1/2. An unstable loop is a finding, not an error."""
    results = tmp_path / "results"
    proc = forcectl(
        "analyze", "stability", "--g", "1", "--r", "1", "--json", "--results", str(results)
    )
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    (loop,) = data["loops"]
    assert loop["stable"] is False
    assert loop["real_poles"] is True
    poles = sorted(loop["poles"])  # [re, im] pairs
    np.testing.assert_allclose(poles, [[-1.0, 0.0], [0.5, 0.0]], rtol=0, atol=1e-12)
    assert loop["spectral_radius"] == 1.0
    assert (loop["G"], loop["R"]) == (1.0, 1.0)
    assert Path(data["out_dir"]) == only_folder(results)


def test_task_writes_the_folder_with_one_loop_per_force_constraint(tmp_path):
    """wipe_circle.yaml: every figure and report.md; stability.json has one loop per force
    constraint of the file, with G = δ1/Ts from the file (Ts its cycle_time)."""
    task_file = TASKS / "wipe_circle.yaml"
    spec = yaml.safe_load(task_file.read_text())
    constraints = force_constraints(task_file)
    assert len(constraints) == 2  # wipe: force_bounds and force

    results = tmp_path / "results"
    proc = forcectl("analyze", "stability", str(task_file), "--results", str(results))
    assert proc.returncode == 0, proc.stderr
    out = only_folder(results)
    assert f"results: {out}" in " ".join(proc.stdout.split())
    for name in (*FIGURES, "report.md", "stability.json"):
        path = out / name
        assert path.is_file() and path.stat().st_size > 0, name
    for name in FIGURES:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    report = (out / "report.md").read_text()
    for name in FIGURES:
        assert name in report, name

    loops = json.loads((out / "stability.json").read_text())["loops"]
    assert len(loops) == len(constraints)
    Ts = spec["cycle_time"]
    K_amb = spec["scene"]["surface"]["stiffness"]
    for loop, (phase, kind, params) in zip(loops, constraints, strict=True):
        assert loop["name"].startswith(f"phase '{phase}': {kind}(")
        assert loop["G"] == params["delta1"] / Ts
        assert loop["delta1"] == params["delta1"]
        assert loop["Ts"] == Ts
        assert loop["K_amb"] == K_amb
        assert loop["R"] == params.get("stiffness", K_amb) / K_amb  # K defaults to K_amb
        assert loop["stable"] is True


def test_task_without_a_force_constraint_is_refused_with_nothing_written(tmp_path):
    task_file = TASKS / "identify_friction.yaml"
    assert force_constraints(task_file) == []
    results = tmp_path / "results"
    proc = forcectl("analyze", "stability", str(task_file), "--results", str(results))
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1, proc.stderr
    assert "no force constraint" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not results.exists() or not any(results.iterdir())


def refused(tmp_path: Path, *args: str) -> str:
    """Run ``analyze stability`` expecting exit 2, one line on stderr and no results."""
    results = tmp_path / "results"
    proc = forcectl("analyze", "stability", *args, "--results", str(results))
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert not results.exists() or not any(results.iterdir())
    return proc.stderr


def test_kamb_range_upside_down_is_refused(tmp_path):
    assert "2000:500" in refused(tmp_path, "--g", "25", "--r", "1", "--kamb-range", "2000:500")


def test_kamb_range_not_numbers_is_refused(tmp_path):
    assert "abc" in refused(tmp_path, "--g", "25", "--r", "1", "--kamb-range", "abc")


def test_task_and_g_together_are_refused(tmp_path):
    assert "--g and --r, not both" in refused(tmp_path, str(TASKS / "wipe_circle.yaml"), "--g", "3")


def test_the_upper_case_names_of_before_still_work_unlisted(tmp_path):
    """``--G``/``--R`` were the options' names: scripts that use them get the same loop,
    and ``--help`` lists only ``--g``/``--r``."""
    given = [
        forcectl("analyze", "stability", g, "25", r, "1", "--json", "--results", str(tmp_path))
        for g, r in (("--g", "--r"), ("--G", "--R"))
    ]
    assert [p.returncode for p in given] == [0, 0], [p.stderr for p in given]
    lower, upper = (json.loads(p.stdout)["loops"] for p in given)
    assert upper == lower
    shown = forcectl("analyze", "stability", "--help").stdout
    assert "--g " in shown and "--r " in shown
    assert "--G" not in shown and "--R" not in shown


def test_validate_prints_a_force_loop_line_per_constraint_before_ok():
    task_file = TASKS / "wipe_circle.yaml"
    proc = forcectl("validate", str(task_file))
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[-1].endswith("ok (4 phases: home, approach, wipe, retract)")
    loop_lines = [i for i, line in enumerate(lines) if line.startswith("force loop ")]
    constraints = force_constraints(task_file)
    assert len(loop_lines) == len(constraints)
    assert max(loop_lines) < len(lines) - 1
    for i, (phase, kind, params) in zip(loop_lines, constraints, strict=True):
        assert lines[i].startswith(f"force loop phase '{phase}': {kind}(")
        G = params["delta1"] / yaml.safe_load(task_file.read_text())["cycle_time"]
        assert f"G = {G:.4g}, R = 1:" in lines[i]
        assert "(stable, real poles)" in lines[i]
