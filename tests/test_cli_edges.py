"""Output edges of every ``kinsym`` command: a full disk, a closed or broken
stdout, a closed or full stderr. Each gives one line on the stream that is
left and a non-zero exit, never a traceback; warnings are single lines."""

from __future__ import annotations

import errno
import io
import json
import os
import subprocess
import sys

import pytest

from tests.conftest import REPO

COMMANDS = ["fourbar", "focal", "spherical", "design", "chart", "reproduce"]
FOURBAR = ["fourbar", "--rho", "0.46", "--digits", "none"]
BAD = {"fourbar": ["--rho", "-1"], "focal": ["--s", "2"],
       "spherical": ["--n", "-3"], "design": ["--wheelbase", "-1", "--track", "1",
                                              "--max-inner", "40"],
       "chart": ["--rho", "abc"], "reproduce": ["--no-such-flag"]}


def _run(args, *, stdout="pipe", stderr="pipe", env=None, timeout=300):
    """``python -m kinsym ARGS`` with stdout/stderr as a pipe, /dev/full, a
    closed descriptor or a pipe whose reader is gone."""
    opened, closers, close_fds = [], [], []

    def target(kind, fd):
        if kind == "pipe":
            return subprocess.PIPE
        if kind == "full":
            f = open("/dev/full", "w")  # noqa: SIM115
            opened.append(f)
            return f
        if kind == "broken":
            r, w = os.pipe()
            os.close(r)
            closers.append(w)
            return w
        if kind == "closed":
            close_fds.append(fd)
            return None
        raise ValueError(kind)

    out, err = target(stdout, 1), target(stderr, 2)

    def preexec():
        for fd in close_fds:
            os.close(fd)

    full_env = {**os.environ, **(env or {})}
    try:
        proc = subprocess.run([sys.executable, "-m", "kinsym", *args], stdout=out,
                              stderr=err, cwd=REPO, env=full_env, timeout=timeout,
                              preexec_fn=preexec if close_fds else None, text=True)
    finally:
        for f in opened:
            f.close()
        for w in closers:
            os.close(w)
    return proc


def _one_clean_line(text: str) -> str:
    lines = (text or "").splitlines()
    assert len(lines) == 1, text
    assert "Traceback" not in text and "RuntimeWarning" not in text
    return lines[0]


def _args(cmd: str) -> list[str]:
    return FOURBAR if cmd == "fourbar" else [cmd, "--help"]


EDGES = [(cmd, "full") for cmd in COMMANDS] + [("fourbar", "closed"),
                                               ("fourbar", "broken"),
                                               ("reproduce", "closed"),
                                               ("chart", "broken")]


@pytest.mark.parametrize("cmd, edge", EDGES)
def test_stdout_edges(cmd, edge):
    res = _run(_args(cmd), stdout=edge)
    assert res.returncode == 1, res.stderr
    line = _one_clean_line(res.stderr)
    assert "cannot write the output" in line and line.startswith("kinsym")


@pytest.mark.parametrize("edge", ["full", "closed", "broken"])
def test_stdout_edges_of_a_computed_result(edge):
    res = _run(["focal", "--json"], stdout=edge)
    assert res.returncode == 1
    assert "cannot write the output" in _one_clean_line(res.stderr)


@pytest.mark.parametrize("cmd, edge", [(cmd, "closed") for cmd in COMMANDS]
                         + [("fourbar", "full"), ("focal", "full")])
def test_stderr_edges_on_bad_input(cmd, edge):
    """With stderr gone, the failed run's one line goes to stdout (which then
    holds no result) and the exit code still says what happened."""
    res = _run([cmd, *BAD[cmd]], stderr=edge)
    assert res.returncode == 2
    assert "error" in _one_clean_line(res.stdout)


@pytest.mark.parametrize("edge", ["closed", "full"])
def test_stderr_edges_on_success_keep_stdout_clean(edge, tmp_path):
    # a damaged cache makes a warning, which must not reach stdout
    env = {"KINSYM_CACHE_DIR": str(tmp_path), "KINSYM_NO_CACHE": ""}
    assert _run([*FOURBAR, "--json"], env=env).returncode == 0
    for f in tmp_path.glob("fourbar-*.json"):
        f.write_text("{}")
    res = _run([*FOURBAR, "--json"], stderr=edge, env=env)
    assert res.returncode == 0
    assert json.loads(res.stdout)["global_minimum"] is not None


def test_stdout_and_stderr_both_gone():
    res = _run(FOURBAR, stdout="full", stderr="closed")
    assert res.returncode == 1


def test_numerical_warnings_never_reach_the_terminal():
    res = _run(["fourbar", "--rho", "1e-50"])
    assert res.returncode == 2
    line = _one_clean_line(res.stderr)
    assert "RuntimeWarning" not in res.stderr and "rho=1e-50" in line
    assert res.stdout == ""


def test_cache_repair_is_one_warning_line(tmp_path):
    env = {"KINSYM_CACHE_DIR": str(tmp_path), "KINSYM_NO_CACHE": ""}
    first = _run(FOURBAR, env=env)
    assert first.returncode == 0 and first.stderr == ""
    (path,) = tmp_path.glob("fourbar-*.json")
    path.write_text(json.dumps({"exprs": [1, 2]}))
    res = _run(FOURBAR, env=env)
    assert res.returncode == 0 and res.stdout == first.stdout
    line = _one_clean_line(res.stderr)
    assert str(path) in line and "re-derived" in line
    again = _run(FOURBAR, env=env)  # repaired: silent again
    assert again.returncode == 0 and again.stderr == ""


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_fifo_in_the_cache_does_not_hang_the_cli(tmp_path):
    env = {"KINSYM_CACHE_DIR": str(tmp_path), "KINSYM_NO_CACHE": ""}
    first = _run(FOURBAR, env=env)
    for path in tmp_path.glob("*.json"):
        path.unlink()
        os.mkfifo(path)
    res = _run(FOURBAR, env=env, timeout=120)
    assert res.returncode == 0 and res.stdout == first.stdout
    lines = res.stderr.splitlines()
    assert lines and all("not a regular file" in ln for ln in lines)
    assert "Traceback" not in res.stderr


@pytest.mark.parametrize("value", ["TRUE", "on", "Yes"])
def test_no_cache_spellings_from_the_cli(tmp_path, value):
    env = {"KINSYM_CACHE_DIR": str(tmp_path), "KINSYM_NO_CACHE": value}
    res = _run(FOURBAR, env=env)
    assert res.returncode == 0 and not list(tmp_path.iterdir())


# -- in process (fast): the same rules through main() ---------------------------


class _Failing(io.StringIO):
    def __init__(self, exc):
        super().__init__()
        self.exc = exc

    def write(self, s):
        raise self.exc

    def flush(self):
        raise self.exc


@pytest.mark.parametrize("exc", [OSError(errno.ENOSPC, "No space left on device"),
                                 BrokenPipeError(errno.EPIPE, "Broken pipe"),
                                 ValueError("I/O operation on closed file.")])
def test_in_process_stdout_failure(monkeypatch, capsys, exc):
    from kinsym.cli import main

    monkeypatch.setattr(sys, "stdout", _Failing(exc))
    assert main(FOURBAR) == 1
    line = _one_clean_line(capsys.readouterr().err)
    assert "cannot write the output" in line


def test_in_process_closed_stdout(monkeypatch, capsys):
    from kinsym.cli import main

    monkeypatch.setattr(sys, "stdout", None)
    assert main(["fourbar", "--help"]) == 1
    assert "standard output is closed" in capsys.readouterr().err


def test_in_process_closed_stderr(monkeypatch, capsys):
    from kinsym.cli import main

    monkeypatch.setattr(sys, "stderr", None)
    assert main(["fourbar", "--rho", "-1"]) == 2
    assert sys.stderr is None  # restored
    assert "rho=-1" in _one_clean_line(capsys.readouterr().out)


def test_keyboard_interrupt_is_one_line(monkeypatch, capsys):
    from kinsym.cli import main
    from kinsym.fourbar import cli as fourbar_cli

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(fourbar_cli, "run", interrupted)
    assert main(FOURBAR) == 130
    assert "interrupted" in _one_clean_line(capsys.readouterr().err)


def test_other_warnings_are_one_line(monkeypatch, capsys):
    import warnings

    from kinsym.cli import main
    from kinsym.fourbar import cli as fourbar_cli

    def warns(args):
        warnings.warn("something odd\nacross lines", UserWarning, stacklevel=1)
        warnings.warn("overflow encountered", RuntimeWarning, stacklevel=1)
        return "done"

    monkeypatch.setattr(fourbar_cli, "run", warns)
    with warnings.catch_warnings():
        warnings.simplefilter("default")
        assert main(FOURBAR) == 0
    cap = capsys.readouterr()
    assert cap.out == "done\n"
    assert _one_clean_line(cap.err) == "kinsym: UserWarning: something odd across " \
        "lines"
