"""The input contract shared by every public entry point.

Every check raises :class:`InputError` whose message names the parameter, the
value received and what is allowed, so the CLI can print it as one line.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from numbers import Integral, Real

__all__ = [
    "InputError",
    "NumericalError",
    "check_finite",
    "check_positive",
    "check_int",
    "check_interval",
    "collect",
    "MissingExtraError",
    "OutputWriteError",
    "ClusterError",
    "require_extra",
]


class InputError(ValueError):
    """A parameter outside its allowed range (a ValueError subclass)."""


class NumericalError(RuntimeError):
    """A computation that cannot be completed or certified; never silent."""


class OutputWriteError(RuntimeError):
    """A result that could not be written (a full disk, a file-size limit);
    whatever was there before is left as it was. The CLI exits 1."""


class ClusterError(RuntimeError):
    """Work sent to a cluster that did not come back (a worker or the
    scheduler lost); the message names what was lost. The CLI exits 1."""


class MissingExtraError(InputError):
    """An optional part of kinsym whose packages are not installed; the message
    names the extra that provides them (the CLI prints it and exits 2)."""

    def __init__(self, what: str, extra: str, missing: Iterable[str]):
        self.what, self.extra, self.missing = what, extra, tuple(missing)
        super().__init__(
            f"{what} needs the optional extra kinsym[{extra}] (missing: "
            f"{', '.join(self.missing)}); allowed: pip install 'kinsym[{extra}]'")


def require_extra(what: str, extra: str, *modules: str) -> None:
    """Raise :class:`MissingExtraError` unless every module can be imported
    (looked up, not imported: a heavy package costs nothing here)."""
    import importlib.util

    missing = []
    for name in modules:
        try:
            found = importlib.util.find_spec(name) is not None
        except (ImportError, ValueError):  # a parent package missing, or None
            found = False
        if not found:
            missing.append(name)
    if missing:
        raise MissingExtraError(what, extra, missing)


def _fmt(value: object) -> str:
    return repr(value) if not isinstance(value, float) else f"{value!r}"


def _is_bool(value: object) -> bool:
    """Python's and numpy's booleans (numpy's is neither bool nor Integral)."""
    t = type(value)
    return isinstance(value, bool) or (
        t.__module__ == "numpy" and t.__name__ in ("bool", "bool_"))


def _as_real(name: str, value: object) -> float:
    if _is_bool(value):  # True is an int in Python, not a length
        raise InputError(
            f"{name}={value!r} is a boolean; allowed: a finite real number")
    if not isinstance(value, Real):
        try:
            value = float(value)  # accepts numpy scalars, mpf, Fraction, str
        except (TypeError, ValueError):
            raise InputError(
                f"{name}={_fmt(value)} is not a number; allowed: a finite real number"
            ) from None
    return float(value)


def check_finite(name: str, value: object) -> float:
    """Return ``value`` as float; raise unless it is a finite real number."""
    v = _as_real(name, value)
    if not math.isfinite(v):
        raise InputError(f"{name}={_fmt(value)} is not finite; allowed: a finite real")
    return v


def check_positive(name: str, value: object, *, upper: float | None = None,
                   upper_closed: bool = False) -> float:
    """A finite real in (0, upper) ((0, upper] when ``upper_closed``), or
    (0, inf) when upper is None."""
    v = check_finite(name, value)
    above = upper is not None and (v > upper if upper_closed else v >= upper)
    if v <= 0 or above:
        if upper is None:
            allowed = f"{name} > 0"
        elif not upper_closed:
            allowed = f"0 < {name} < {upper:g}"
        elif v <= 0:
            allowed = f"{name} > 0 (and {name} <= {upper:g})"
        else:
            allowed = f"0 < {name} <= {upper:g}"
        raise InputError(f"{name}={_fmt(value)} is out of range; allowed: {allowed}")
    return v


def check_interval(
    name: str, value: object, lo: float, hi: float, *, closed: bool = False
) -> float:
    """A finite real inside (lo, hi), or [lo, hi] when ``closed``."""
    v = check_finite(name, value)
    inside = lo <= v <= hi if closed else lo < v < hi
    if not inside:
        br = ("[", "]") if closed else ("(", ")")
        raise InputError(
            f"{name}={_fmt(value)} is out of range; allowed: "
            f"{br[0]}{lo:g}, {hi:g}{br[1]}"
        )
    return v


def check_int(name: str, value: object, lo: int, hi: int | None = None) -> int:
    """An integer in [lo, hi] (hi=None: no upper bound)."""
    if hi is None:
        allowed = f"an integer >= {lo}"
    elif hi < lo:  # e.g. an index into an empty list
        allowed = f"none (the range [{lo}, {hi}] is empty)"
    else:
        allowed = f"an integer in [{lo}, {hi}]"
    if _is_bool(value) or not isinstance(value, Integral):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise InputError(
                f"{name}={_fmt(value)} is not an integer; allowed: {allowed}")
    v = int(value)
    if v < lo or (hi is not None and v > hi):
        raise InputError(f"{name}={v!r} is out of range; allowed: {allowed}")
    return v


def collect(checks: Iterable[tuple]) -> list:
    """Run every ``(func, *args)`` check and raise one InputError naming all problems.

    Returns the checked values in order when all pass.
    """
    values, problems = [], []
    for func, *args in checks:
        try:
            values.append(func(*args))
        except InputError as exc:
            problems.append(str(exc))
            values.append(None)
    if problems:
        raise InputError("; ".join(problems))
    return values


def check_real_input(name: str, value: object) -> object:
    """Refuse what float() would silently misread: booleans (numpy's too),
    complex numbers (the imaginary part would be dropped), None and masked
    values. Returns ``value`` unchanged otherwise."""
    import numpy as np

    if value is None:
        raise InputError(f"{name}=None is missing; allowed: a finite real number")
    if value is np.ma.masked or isinstance(value, np.ma.MaskedArray):
        raise InputError(f"{name} is a masked value; allowed: a finite real number")
    if isinstance(value, bool | np.bool_):
        raise InputError(f"{name}={value!r} is a boolean; allowed: a finite real "
                         "number")
    if isinstance(value, complex | np.complexfloating):
        raise InputError(f"{name}={value!r} is complex; allowed: a finite real "
                         "number (the imaginary part is never dropped)")
    return value


def real_array(name: str, value: object):
    """``value`` as a 1-D float array (a scalar gives one element) under the
    rule of :func:`check_real_input`, element by element: a masked array is
    refused where any element is masked; None, booleans, complex values and
    strings are refused naming the first offending element."""
    import numpy as np

    if isinstance(value, np.ma.MaskedArray):
        mask = np.ma.getmaskarray(value)
        if mask.any():
            i = int(np.flatnonzero(mask.reshape(-1))[0])
            raise InputError(f"{name}[{i}] is masked ({int(mask.sum())} masked "
                             "elements); allowed: finite real numbers, no mask")
        value = np.ma.getdata(value)
    try:
        arr = np.asarray(value)
    except ValueError:  # ragged nesting
        raise InputError(f"{name} is not a flat sequence of numbers; allowed: a "
                         "scalar or a 1-D array") from None
    if arr.dtype.kind == "b":
        raise InputError(f"{name} holds booleans; allowed: finite real numbers")
    if arr.dtype.kind == "c":
        raise InputError(f"{name} holds complex numbers; allowed: finite real "
                         "numbers (the imaginary part is never dropped)")
    if arr.ndim > 1:
        raise InputError(f"{name} has shape {arr.shape}; allowed: a scalar or a "
                         "1-D array")
    if arr.dtype.kind in "iuf":
        return np.atleast_1d(arr.astype(float))
    flat = np.atleast_1d(arr).reshape(-1)
    out = np.empty(flat.size)
    for i, v in enumerate(flat):
        label = f"{name}[{i}]" if arr.ndim else name
        check_real_input(label, v)
        out[i] = _as_real(label, v) if not isinstance(v, str) else _no_str(label,
                                                                            str(v))
    return out


def _no_str(name: str, value: str) -> float:
    raise InputError(f"{name}={value!r} is not numeric (a string); allowed: a "
                     "finite real number")
