"""Reading a JSON document from a file or stdin, with bounds, for the CLI.

The document's size, nesting depth and the length of every number literal are
bounded *before* anything is converted, so neither a 5,000-deep nesting nor a
number of 5,000 digits reaches Python's recursive decoder or its int/str
limit. An over-long number becomes :class:`LongNumber`, which the caller's
field check refuses by name, like any other value of the wrong kind. Every
problem is an :class:`~kinsym.errors.InputError` naming the parameter.
"""

from __future__ import annotations

import json
import re
import sys
from typing import IO

from kinsym.errors import InputError

__all__ = ["LongNumber", "read_json", "loads_bounded", "MAX_BYTES", "MAX_DEPTH",
           "MAX_NUMBER_CHARS"]

MAX_BYTES = 16 * 2**20
MAX_DEPTH = 64
MAX_NUMBER_CHARS = 64  # a float64 needs at most 24 characters

_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)
_BRACKET = re.compile(r"[\[\]{}]")


class LongNumber(str):
    """A JSON number literal longer than MAX_NUMBER_CHARS (kept as text)."""

    def __repr__(self) -> str:
        return f"<a number of {len(self)} characters>"


def _number(convert):
    def parse(text: str):
        return LongNumber(text) if len(text) > MAX_NUMBER_CHARS else convert(text)

    return parse


def _depth_ok(text: str) -> int:
    """The nesting depth, counted outside strings (stops past MAX_DEPTH)."""
    depth = deepest = 0
    for m in _BRACKET.finditer(_STRING.sub('""', text)):
        depth += 1 if m.group() in "[{" else -1
        if depth > deepest:
            deepest = depth
            if deepest > MAX_DEPTH:
                break
    return deepest


def loads_bounded(text: str, param: str, source: str) -> object:
    """``json.loads`` within the bounds; InputError naming ``param``."""
    where = f"{param}={source!r}"
    if _depth_ok(text) > MAX_DEPTH:
        raise InputError(f"{where} nests JSON deeper than {MAX_DEPTH} levels; "
                         "allowed: 'kinsym fourbar --json' output")
    try:
        return json.loads(text, parse_int=_number(int), parse_float=_number(float),
                          parse_constant=float)
    except json.JSONDecodeError as exc:
        raise InputError(f"{where} is not JSON ({exc.msg} at line {exc.lineno} "
                         f"column {exc.colno}); allowed: 'kinsym fourbar --json' "
                         "output") from None
    except (RecursionError, ValueError) as exc:  # bounded above; defensive
        raise InputError(f"{where} cannot be read as JSON ({type(exc).__name__}); "
                         "allowed: 'kinsym fourbar --json' output") from None


def _read_bytes(fh: IO[bytes], where: str) -> bytes:
    raw = fh.read(MAX_BYTES + 1)
    if raw is None:  # a non-blocking stream with nothing to read
        raw = b""
    if len(raw) > MAX_BYTES:
        raise InputError(f"{where} is larger than {MAX_BYTES} bytes; allowed: "
                         "'kinsym fourbar --json' output")
    return raw


def read_json(source: str, param: str = "--from-fourbar",
              stdin: IO | None = None) -> object:
    """The JSON document in file ``source`` (``'-'``: stdin), bounded."""
    where = f"{param}={source!r}"
    try:
        if source == "-":
            stream = sys.stdin if stdin is None else stdin
            if stream is None:
                raise InputError(f"{where} reads stdin, which is closed; allowed: "
                                 "a readable JSON file or '-' with a pipe")
            buf = getattr(stream, "buffer", None)
            raw = _read_bytes(buf, where) if buf is not None else \
                stream.read(MAX_BYTES + 1).encode("utf-8", "surrogateescape")
        else:
            with open(source, "rb") as fh:
                raw = _read_bytes(fh, where)
    except InputError:
        raise
    except OSError as exc:
        raise InputError(f"{where}: {exc.strerror or type(exc).__name__}; allowed: "
                         "a readable JSON file or '-'") from None
    except ValueError as exc:  # e.g. an embedded NUL in the path, a closed stream
        raise InputError(f"{where} cannot be read ({' '.join(str(exc).split())}); "
                         "allowed: a readable JSON file or '-'") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f"{where} is not UTF-8 text; allowed: 'kinsym fourbar "
                         "--json' output") from None
    return loads_bounded(text, param, source)
