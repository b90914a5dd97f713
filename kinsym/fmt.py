"""Numbers as text, to the precision a computation guarantees.

A float computed on two CPUs can differ in its last bits (numpy's AVX-512 and
AVX2 sin/cos differ by an ulp; an optimizer amplifies that), so a printed
digit is reproducible only when the value does not sit on a rounding boundary
of that digit. The rules:

- :func:`fixed` prints a fixed number of decimals and never prints ``-0.00``
  (a value that rounds to zero has no sign);
- :func:`on_boundary` says whether a value is within a relative ``rtol`` of a
  rounding boundary at ``decimals`` places, i.e. whether its last printed
  digit can flip between machines;
- :func:`agree` is the inverse check, used where a committed output is compared
  with a fresh one: two texts agree when they are identical apart from decimal
  numbers that differ by at most one unit in their last printed place (same
  number of places, same column width). Integers, words and layout are
  compared exactly.

>>> fixed(-0.0004, 3), fixed(2.5, 2, width=7)
('0.000', '   2.50')
>>> agree("alpha3 96.7950 deg", "alpha3 96.7949 deg")
True
>>> agree("alpha3 96.7950 deg", "alpha3 96.7947 deg"), agree("4 roots", "5 roots")
(False, False)
"""

from __future__ import annotations

import math
import re
from decimal import Decimal

__all__ = ["fixed", "sci", "on_boundary", "agree", "disagreements"]


def fixed(value, decimals: int, width: int = 0) -> str:
    """``value`` with ``decimals`` places, right-aligned in ``width`` columns;
    a value that prints as zero is printed without a sign; NaN prints 'nan'."""
    v = float(value)
    text = f"{v:{width}.{decimals}f}"
    if text.lstrip().startswith("-") and float(text) == 0.0:
        text = f"{0.0:{width}.{decimals}f}"
    return text


def sci(value, digits: int, width: int = 0) -> str:
    """``value`` in e-notation with ``digits`` places in the mantissa; a value
    that prints as zero has no sign."""
    v = float(value)
    text = f"{v:{width}.{digits}e}"
    if text.lstrip().startswith("-") and float(text) == 0.0:
        text = f"{0.0:{width}.{digits}e}"
    return text


def on_boundary(value, decimals: int, rtol: float = 1e-9, atol: float = 0.0
                ) -> bool:
    """True when ``value`` moved by ``rtol * |value| + atol`` either way can
    print differently at ``decimals`` places (its last digit is not
    guaranteed). ``-0`` against ``0`` does not count: :func:`fixed` prints
    both alike."""
    v = float(value)
    if not math.isfinite(v):
        return False
    tol = rtol * abs(v) + atol
    return fixed(v - tol, decimals) != fixed(v + tol, decimals)


# a number with the blanks that right-align it in its column
_NUMBER = re.compile(r"(?P<pad>[ \t]*)(?P<num>[-+]?(?:\d+\.\d*|\.\d+|\d+)"
                     r"(?:[eE][-+]?\d+)?)")


def _places(num: str) -> tuple[int, int] | None:
    """(decimals, exponent) of a decimal number, None for an integer."""
    mant, _, exp = num.lower().partition("e")
    if "." not in mant and not exp:
        return None
    decimals = len(mant.partition(".")[2])
    return decimals, int(exp) if exp else 0


def _token_problem(a: tuple[str, str], b: tuple[str, str]) -> str | None:
    (pad_a, num_a), (pad_b, num_b) = a, b
    if pad_a + num_a == pad_b + num_b:
        return None
    pa, pb = _places(num_a), _places(num_b)
    if pa is None or pb is None:
        return f"{num_a} != {num_b}"
    if pa[0] != pb[0] or ("e" in num_a.lower()) != ("e" in num_b.lower()):
        return f"{num_a} and {num_b} are printed to different places"
    if (pad_a or pad_b) and len(pad_a + num_a) != len(pad_b + num_b):
        return f"{num_a!r} and {num_b!r} take different widths"
    unit = Decimal(1).scaleb(max(pa[1], pb[1]) - pa[0])
    if abs(Decimal(num_a) - Decimal(num_b)) > unit:
        return f"{num_a} and {num_b} differ by more than one unit in the last place"
    return None


def disagreements(a: str, b: str) -> list[str]:
    """Why ``a`` and ``b`` do not :func:`agree` (empty when they do)."""
    if a == b:
        return []
    parts_a, parts_b = _NUMBER.split(a), _NUMBER.split(b)
    # split with two groups: text, pad, num, text, pad, num, ..., text
    if len(parts_a) != len(parts_b):
        return ["different numbers of numbers"]
    out = []
    for i in range(0, len(parts_a), 3):
        if parts_a[i] != parts_b[i]:
            out.append(f"text {parts_a[i]!r} != {parts_b[i]!r}")
        if i + 2 < len(parts_a):
            p = _token_problem((parts_a[i + 1], parts_a[i + 2]),
                               (parts_b[i + 1], parts_b[i + 2]))
            if p:
                out.append(p)
    return out


def agree(a: str, b: str) -> bool:
    """True when texts ``a`` and ``b`` are the same apart from decimals that
    differ by at most one unit in their last printed place (see the module
    docstring)."""
    return not disagreements(a, b)
