"""The README's commands and Python blocks run as a reader runs them: each
``kinsym`` command line in a shell, each Python block in a fresh interpreter
(the Dask snippet runs against real processes in test_distributed.py)."""

from __future__ import annotations

import json
import os
import shlex
import subprocess
import sys

import pytest

from tests._readme import REPO_ROOT, kinsym_commands, python_block

KINSYM = f"{shlex.quote(sys.executable)} -m kinsym"
COMMANDS = kinsym_commands()


def _env() -> dict:
    return {**os.environ, "PYTHONPATH": str(REPO_ROOT), "MPLBACKEND": "Agg"}


def test_the_readme_lists_the_commands_a_newcomer_needs():
    words = " ".join(COMMANDS)
    for sub in ("fourbar", "focal", "spherical", "design", "chart"):
        assert f"kinsym {sub}" in words


@pytest.mark.slow
@pytest.mark.parametrize("command", COMMANDS, ids=range(len(COMMANDS)))
def test_readme_command_runs(command, tmp_path):
    shell = command.replace(".venv/bin/kinsym", KINSYM)
    res = subprocess.run(shell, shell=True, capture_output=True, text=True,
                         cwd=tmp_path, env=_env(), timeout=300)
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stderr
    if "--json" in command:
        doc = json.loads(res.stdout)
        assert "NaN" not in res.stdout and doc
    if "--out" in command:
        out = tmp_path / shlex.split(command)[shlex.split(command).index("--out") + 1]
        assert out.is_dir() and any(out.iterdir())


def test_readme_python_block_runs(tmp_path):
    code = python_block("from kinsym.fourbar import synthesize")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True,
                         text=True, cwd=tmp_path, env=_env(), timeout=300)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert len(lines) == 4 and lines[0].split()[0] in {"minimum", "saddle"}
