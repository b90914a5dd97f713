"""CLI fuzz: random and garbage arguments never give a traceback; the exit
code is 0 or 2 (2: exactly one stderr line); no NaN/inf is printed.

Seeded and bounded.
"""

from __future__ import annotations

import random
import re

import pytest

GARBAGE = ["", " ", "0", "-0", "1", "-1", "2", "3", "0.5", "-0.5", "1e400", "-1e400",
           "1e-320", "nan", "NaN", "-nan", "inf", "-inf", "Infinity", "abc", "1,5",
           "0x10", "1_000", "None", "true", "3.5", "-3", "40", "1" * 400,
           "\u0661\u0662", "\uff10.5", "\u00bd", "\U0001f4a5", "\u00e9t\u00e9",
           "--", "-", "--json", "%s%n", "1e3", "9" * 30]
A1_VALUES = ["1", "0.5", "2.5", "0", "-1", "nan", "inf", "abc", "", "1e-320",
             "1e308", "1e6", "1e7"]

SPECS = {
    "fourbar": {"--rho": 1, "--phi1": 2, "--n": 1, "--digits": 1, "--a1": 1,
                "--certify": 0, "--json": 0},
    "focal": {"--a": 1, "--b": 1, "--c": 1, "--d": 1, "--s": 1, "--beta": 1,
              "--open": 0, "--root": 1, "--phi1": 2, "--index": 1, "--json": 0,
              "--from-fourbar": 1},
    "spherical": {"--theta0": 1, "--gamma0": 1, "--alpha1": 1, "--n": 1, "--k": 1,
                  "--spacing": 1, "--grid-step": 1, "--json": 0},
}
VALID = {
    "--rho": ["0.46", "0.6", "0.3", "1.2", "9.9", "0.05"],
    "--phi1": ["-40", "31.1918", "-61", "41", "-10", "5", "-89", "89", "20"],
    "--n": ["3", "5", "40", "200", "1000"],
    "--digits": ["none", "15", "20", "float"],
    "--root": ["short", "long"], "--spacing": ["theta", "phi1"],
    "--grid-step": ["10", "30", "45"], "--n:spherical": ["3", "10", "40"],
    "--from-fourbar": ["/nonexistent/x.json", "", "\u00e9.json"],
}
NUMBER = re.compile(r"(?<![\w.])[-+]?(nan|inf(inity)?)(?![\w.])", re.IGNORECASE)


def _available() -> list[str]:
    return list(SPECS)


def _value(rng: random.Random, cmd: str, opt: str) -> str:
    if opt == "--a1":
        return rng.choice(A1_VALUES)
    key = f"{opt}:{cmd}" if f"{opt}:{cmd}" in VALID else opt
    if key in VALID and rng.random() < 0.6:
        return rng.choice(VALID[key])
    if rng.random() < 0.5:
        return repr(rng.uniform(-100, 100))
    return rng.choice(GARBAGE)


def _argv(rng: random.Random, cmd: str) -> list[str]:
    spec = SPECS[cmd]
    argv = [cmd]
    opts = rng.sample(sorted(spec), rng.randint(0, len(spec)))
    if cmd == "fourbar" and "--rho" not in opts and rng.random() < 0.7:
        opts.append("--rho")
    for opt in opts:
        argv.append(opt)
        n = spec[opt]
        if rng.random() < 0.08:  # wrong number of values
            n = max(0, n + rng.choice((-1, 1)))
        argv.extend(_value(rng, cmd, opt) for _ in range(n))
    if rng.random() < 0.1:
        argv.insert(rng.randrange(1, len(argv) + 1), rng.choice(GARBAGE))
    return argv


def _check(code: int, out: str, err: str, argv) -> None:
    assert code in (0, 2), (argv, code, err)
    assert "Traceback" not in err and "Traceback" not in out, argv
    if code == 2:
        assert len(err.splitlines()) == 1, (argv, err)
        assert out == "", argv
    else:
        assert not NUMBER.search(out), (argv, NUMBER.search(out))


@pytest.mark.parametrize("cmd", _available())
def test_fuzz_in_process(cli, cmd):
    rng = random.Random(f"kinsym-fuzz-{cmd}")
    n_ok = 0
    for _ in range(150):
        argv = _argv(rng, cmd)
        code, out, err = cli(argv)
        _check(code, out, err, argv)
        n_ok += code == 0
    assert n_ok >= 1 or cmd != "fourbar"  # some runs succeed: not all rejected


@pytest.mark.parametrize("argv", [
    [], ["nosuchcommand"], ["fourbar"], ["fourbar", "--rho", "\U0001f4a5"],
    ["fourbar", "--rho", "0.46", "--n", "1" * 400],
    ["fourbar", "--rho", "0.46", "--phi1", "nan", "inf", "--digits", "none"],
    ["fourbar", "--rho", "1e-320", "--digits", "none"],
])
def test_fuzz_fixed_garbage(cli, argv):
    _check(*cli(argv), argv)


def test_fuzz_subprocess(kinsym_proc):
    rng = random.Random("kinsym-fuzz-subprocess")
    cmds = _available()
    for i in range(4):
        argv = _argv(rng, cmds[i % len(cmds)])
        res = kinsym_proc(["-m", "kinsym", *argv])
        _check(res.returncode, res.stdout, res.stderr, argv)
