"""The input contract: kinsym.errors checks and the four-bar's entry point."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

import kinsym
from kinsym.errors import (
    InputError,
    NumericalError,
    check_finite,
    check_int,
    check_interval,
    check_positive,
    collect,
)
from kinsym.fourbar import synthesize

# -- kinsym.errors ------------------------------------------------------------


def test_error_classes():
    assert issubclass(InputError, ValueError)
    assert issubclass(NumericalError, RuntimeError)
    assert kinsym.InputError is InputError and kinsym.NumericalError is NumericalError


@pytest.mark.parametrize("value, expected", [(1, 1.0), (-2.5, -2.5), ("0.25", 0.25),
                                             (np.float32(0.5), 0.5),
                                             (Fraction(1, 4), 0.25)])
def test_check_finite_accepts(value, expected):
    out = check_finite("v", value)
    assert out == expected and isinstance(out, float)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, "nan", "x", None,
                                   [1.0], 1e400j])
def test_check_finite_rejects(value):
    with pytest.raises(InputError, match=r"^v=.*allowed"):
        check_finite("v", value)


def test_check_finite_rejects_bool():
    with pytest.raises(InputError):
        check_finite("rho", True)


def test_check_positive():
    assert check_positive("a1", 2) == 2.0
    for bad in (0, -1e-300, -3):
        with pytest.raises(InputError, match=r"a1=.* allowed: a1 > 0"):
            check_positive("a1", bad)
    with pytest.raises(InputError, match=r"allowed: 0 < r < 5"):
        check_positive("r", 5, upper=5)


def test_check_interval_open_and_closed():
    assert check_interval("t", 0.5, 0, 1) == 0.5
    with pytest.raises(InputError, match=r"t=1 is out of range; allowed: \(0, 1\)"):
        check_interval("t", 1, 0, 1)
    assert check_interval("t", 1, 0, 1, closed=True) == 1.0
    with pytest.raises(InputError, match=r"allowed: \[0, 1\]"):
        check_interval("t", 1.5, 0, 1, closed=True)


@pytest.mark.parametrize("value", [3, 4.0, np.int64(7)])
def test_check_int_accepts(value):
    out = check_int("n", value, 3, 10)
    assert out == int(value) and type(out) is int


@pytest.mark.parametrize("value, what", [(2, "out of range"), (11, "out of range"),
                                         (3.5, "not an integer"),
                                         ("4", "not an integer"),
                                         (True, "not an integer"),
                                         (math.nan, "not an integer")])
def test_check_int_rejects(value, what):
    with pytest.raises(InputError, match=rf"n=.*{what}; allowed: an integer in "
                       r"\[3, 10\]"):
        check_int("n", value, 3, 10)


def test_collect_names_every_problem():
    ok = collect([(check_finite, "a", 1), (check_int, "n", 5, 3)])
    assert ok == [1.0, 5]
    with pytest.raises(InputError) as exc:
        collect([(check_finite, "a", math.nan), (check_int, "n", 1, 3),
                 (check_positive, "b", 2)])
    msg = str(exc.value)
    assert "a=nan" in msg and "n=1" in msg and "b=" not in msg
    assert "\n" not in msg


# -- the four-bar's input contract --------------------------------------------

BAD = [
    ({"rho": 0}, ["rho=0", "rho > 0"]),
    ({"rho": -0.5}, ["rho=-0.5", "rho > 0"]),
    ({"rho": math.nan}, ["rho=nan", "allowed"]),
    ({"rho": math.inf}, ["rho=inf", "allowed"]),
    ({"rho": 1e300}, ["rho=1e+300", "0 < rho <= 10"]),
    ({"rho": "abc"}, ["rho='abc'", "allowed"]),
    ({"phi1_deg": (0.0, 30.0)}, ["lo", "(-90, 0)"]),
    ({"phi1_deg": (5.0, 30.0)}, ["lo", "(-90, 0)"]),
    ({"phi1_deg": (-40.0, 0.0)}, ["hi", "(0, 65.29"]),
    ({"phi1_deg": (-40.0, -5.0)}, ["hi", "(0, 65.29"]),
    ({"phi1_deg": (-95.0, 30.0)}, ["lo", "(-90, 0)"]),
    ({"phi1_deg": (-40.0, 95.0)}, ["hi", "acot(rho)"]),
    ({"phi1_deg": (-40.0, 65.3)}, ["hi", "acot(rho)"]),  # acot(0.46) = 65.2976
    ({"phi1_deg": (-40.0,)}, ["phi1_deg", "pair"]),
    ({"phi1_deg": None}, ["phi1_deg", "pair"]),
    ({"phi1_deg": (math.nan, 30.0)}, ["lo", "allowed"]),
    ({"n": 2}, ["n=2", "[3, "]),
    ({"n": -5}, ["n=-5", "[3, "]),
    ({"n": 3.5}, ["n=3.5", "integer"]),
    ({"n": "40"}, ["n='40'", "integer"]),
    ({"digits": 14}, ["digits=14", "[15, 1000]"]),
    ({"digits": 1001}, ["digits=1001", "[15, 1000]"]),
    ({"digits": 50.5}, ["digits=50.5", "[15, 1000]"]),
    ({"a1": 0}, ["a1=0", "a1 > 0"]),
    ({"a1": -1.0}, ["a1=-1.0", "a1 > 0"]),
    ({"a1": math.inf}, ["a1=inf", "allowed"]),
]


@pytest.mark.parametrize("kwargs, needles", BAD,
                         ids=[str(sorted(k.items())) for k, _ in BAD])
def test_synthesize_rejects_bad_input(kwargs, needles):
    args = {"rho": 0.46, "digits": None, **kwargs}
    with pytest.raises(InputError) as exc:
        synthesize(**args)
    msg = str(exc.value)
    for needle in needles:
        assert needle in msg, msg
    assert "\n" not in msg


def test_synthesize_collects_all_problems_in_one_error():
    with pytest.raises(InputError) as exc:
        synthesize(-1, phi1_deg=(5, -5), n=2, digits=5, a1=0)
    msg = str(exc.value)
    for needle in ("rho=-1", "lo", "n=2", "digits=5", "a1=0"):
        assert needle in msg


def test_synthesize_accepts_integral_types():
    ref = synthesize(0.46, n=40, digits=None)
    for n in (40.0, np.int64(40)):
        got = synthesize(0.46, n=n, digits=None)
        assert [c.y for c in got.critical_points] == [c.y for c in ref.critical_points]


def test_huge_a1_never_returns_inf():
    try:
        res = synthesize(0.46, digits=None, a1=1e308)
    except InputError as exc:
        assert "a1" in str(exc)
        return
    for c in res.critical_points:
        assert all(math.isfinite(v) for v in (c.a1, c.a2, c.a3, c.a4))


@pytest.mark.parametrize("value", [np.bool_(True), np.bool_(False), True])
def test_numpy_booleans_are_not_numbers(value):
    with pytest.raises(InputError, match=r"^rho=.*boolean"):
        synthesize(value)
    with pytest.raises(InputError, match="boolean"):
        check_finite("v", value)
    with pytest.raises(InputError, match="not an integer"):
        check_int("n", value, 0)


def test_check_int_with_an_empty_range_says_so():
    with pytest.raises(InputError, match=r"index=0 is out of range; allowed: none "
                       r"\(the range \[0, -1\] is empty\)"):
        check_int("index", 0, 0, -1)
