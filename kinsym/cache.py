"""Derived *expressions* (never lambdified functions), shipped and cached.

Each entry is looked up in two places, in this order:

1. the package's own data, ``kinsym/_derived/<name>.json``, written by
   ``scripts/derive_shipped.py`` from a fresh, proven derivation and checked
   against one by the tests. Its key hashes the entry's name, the source of
   the deriving modules and the file format; it is used when that key is the
   current source's. It is as trusted as the code beside it, and is
   spot-checked all the same;
2. otherwise (the deriving source was edited) the user cache
   (``KINSYM_CACHE_DIR``, default ``~/.cache/kinsym``), whose key also hashes
   the versions of sympy, python-flint and kinsym. A file there is only ever
   a regeneration of this machine's own.

``KINSYM_NO_CACHE`` set to a true value (``1``, ``true``, ``yes``, ``on``,
any case) bypasses both and derives afresh.

A cache file is data, never code. Loading it cannot run anything:

* the format is a JSON table of expression nodes (:mod:`kinsym._exprdata`):
  polynomials as exponent vectors with rational coefficients, every other node
  a whitelisted sympy constructor applied to earlier nodes or to checked
  literals; no ``eval``, ``sympify`` or ``parse_expr`` ever sees file content;
* each file carries the SHA-256 of its content under its key, and the file's
  size, nesting depth and numbers are bounded before and while it is parsed;
* a caller's ``validate`` hook checks the loaded expressions independently
  (exact identities at random rational points covering every expression,
  both signs of the angles and every branch) before they are used; a fresh
  derivation is checked by ``prove`` (default: ``validate``).

A user-cache file that fails any of these is re-derived and replaced, with
one warning naming its path; a shipped file that fails is not used (one
warning), and the entry goes on to the user cache. A cache that cannot be
used at all (no home directory, a read-only directory, a FIFO or a directory
in place of a file) is skipped with one warning; results never depend on the
cache.

Kernels can ship too, as the printed code of their lambdified derivation
(:func:`generated_kernels`, ``kinsym/_derived/<name>.py``, package code like
the modules beside it): used while its key, the text of the deriving
modules, is current, so that a numeric computation needs no sympy.
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import json
import os
import stat
import tempfile
import warnings
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # sympy is imported only when an entry is loaded or derived
    import sympy as sp

__all__ = ["CacheWarning", "cache_dir", "cache_key", "cached_expressions",
           "enabled", "generated_kernels", "generated_key", "recording",
           "shipped_document", "source_key", "SHIPPED_DIR"]

_FORMAT = 2
MAX_FILE_BYTES = 64 * 2**20  # the largest derivation file is well below 1 MB
_TRUE = frozenset({"1", "true", "yes", "on", "y", "t"})
#: the derivations shipped with the package (tests point it elsewhere)
SHIPPED_DIR = Path(__file__).resolve().parent / "_derived"


class CacheWarning(UserWarning):
    """The derivation cache was skipped or repaired; results are unaffected."""


def enabled() -> bool:
    """False when ``KINSYM_NO_CACHE`` holds a true value (case-insensitive)."""
    return os.environ.get("KINSYM_NO_CACHE", "").strip().lower() not in _TRUE


def cache_dir() -> Path | None:
    """``KINSYM_CACHE_DIR``, else ``~/.cache/kinsym``; None without a home."""
    env = os.environ.get("KINSYM_CACHE_DIR")
    if env:
        return Path(env)
    if os.environ.get("HOME", "unset").strip() == "":  # '' would expand to '/'
        return None
    try:
        home = Path.home()  # RuntimeError without HOME and without a passwd entry
    except (RuntimeError, KeyError, OSError):
        return None
    return home / ".cache" / "kinsym" if home.is_absolute() else None


def _versions() -> dict[str, str]:
    import flint
    import sympy as sp

    import kinsym

    return {"sympy": sp.__version__, "flint": flint.__version__,
            "kinsym": kinsym.__version__, "format": str(_FORMAT)}


def source_key(name: str, modules: Iterable[ModuleType]) -> str:
    """The shipped data's key: the entry's name, the deriving source, the
    file format (no package versions: the expressions are proven identities,
    and the spot check on load holds them to that under any sympy)."""
    h = hashlib.sha256(f"{name}\0{_FORMAT}".encode())
    for mod in modules:
        h.update(inspect.getsource(mod).encode())
    return h.hexdigest()[:24]


def cache_key(name: str, modules: Iterable[ModuleType]) -> str:
    """The user cache's key: also the versions of sympy, flint and kinsym."""
    h = hashlib.sha256(name.encode())
    for mod in modules:
        h.update(inspect.getsource(mod).encode())
    h.update(json.dumps(_versions(), sort_keys=True).encode())
    return h.hexdigest()[:24]


def _digest(payload: object) -> str:
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


_WARNED: set[tuple] = set()  # one warning per problem and place per process


def _warn(message: str, once: tuple | None = None) -> None:
    if once is not None:
        if once in _WARNED:
            return
        _WARNED.add(once)
    warnings.warn(message, CacheWarning, stacklevel=3)


class _Unusable(Exception):
    """The cache location cannot be used at all (skip, do not replace)."""


class _Damaged(Exception):
    """The file is there but its content is not a valid cache entry."""


def _read(path: Path) -> bytes | None:
    """The file's bytes; None if absent. Never blocks: the file type is checked
    before opening, and the open itself is non-blocking."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise _Unusable(exc.strerror or type(exc).__name__) from None
    if not stat.S_ISREG(st.st_mode):
        raise _Unusable("not a regular file")
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise _Unusable(exc.strerror or type(exc).__name__) from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):  # swapped since the stat
            raise _Unusable("not a regular file")
        chunks, size = [], 0
        while size <= MAX_FILE_BYTES:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise _Unusable(exc.strerror or type(exc).__name__) from None
    finally:
        os.close(fd)
    if size > MAX_FILE_BYTES:
        raise _Damaged(f"larger than {MAX_FILE_BYTES} bytes")
    return b"".join(chunks)


def _document(raw: bytes) -> dict:
    try:
        doc = json.loads(raw.decode("utf-8"))
    except (ValueError, RecursionError) as exc:  # bad UTF-8, bad JSON, too deep
        raise _Damaged(f"not JSON ({type(exc).__name__})") from None
    if not isinstance(doc, dict):
        raise _Damaged("not a JSON object")
    return doc


def _parse(raw: bytes | dict, name: str, key: str) -> dict[str, sp.Basic]:
    from kinsym import _exprdata

    doc = raw if isinstance(raw, dict) else _document(raw)
    if doc.get("format") != _FORMAT or doc.get("key") != key \
            or doc.get("name") != name:
        raise _Damaged("format, name or key does not match")
    payload = doc.get("payload")
    if doc.get("sha256") != _digest(payload):
        raise _Damaged("content hash does not match")
    try:
        return _exprdata.load(payload)
    except _exprdata.FormatError as exc:
        raise _Damaged(str(exc)) from None


def _doc(name: str, key: str, exprs: dict[str, sp.Basic]) -> dict:
    from kinsym import _exprdata

    payload = _exprdata.dump(exprs)
    _exprdata.load(payload)  # never write what the loader would refuse
    return {"format": _FORMAT, "name": name, "key": key,
            "sha256": _digest(payload), "payload": payload}


def shipped_document(name: str, modules: Iterable[ModuleType],
                     exprs: dict[str, sp.Basic]) -> dict:
    """The JSON document of a shipped entry (``scripts/derive_shipped.py``)."""
    import sympy as sp

    return {**_doc(name, source_key(name, modules), exprs),
            "sympy": sp.__version__}  # informational: the deriving sympy


def _write(path: Path, name: str, key: str, exprs: dict[str, sp.Basic]) -> None:
    from kinsym import _exprdata

    try:
        doc = _doc(name, key, exprs)
    except _exprdata.FormatError:
        return  # an expression the data format cannot hold: simply not cached
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{name}-",
                                   suffix=".tmp")
        try:
            with os.fdopen(fd, "w") as fh:
                json.dump(doc, fh, separators=(",", ":"))
            os.chmod(tmp, 0o644)  # as an ordinary file; mkstemp makes it 0600
            os.replace(tmp, path)  # atomic: readers see the old or the new file
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError as exc:
        _warn(f"kinsym: cannot write the derivation cache {path} "
              f"({exc.strerror or type(exc).__name__}); cache skipped",
              once=("write", str(path.parent)))


_RECORDS: list[dict[str, tuple[tuple[ModuleType, ...], dict]]] = []


@contextmanager
def recording() -> Iterator[dict[str, tuple[tuple[ModuleType, ...], dict]]]:
    """Within the block every entry is derived afresh (and proven), never
    read, and recorded as ``{name: (modules, expressions)}``: how
    ``scripts/derive_shipped.py`` and the tests see every entry's fresh
    derivation."""
    record: dict[str, tuple[tuple[ModuleType, ...], dict]] = {}
    _RECORDS.append(record)
    try:
        yield record
    finally:
        _RECORDS.remove(record)


Check = Callable[[dict[str, "sp.Basic"]], object]


def cached_expressions(
    name: str,
    derive: Callable[[], dict[str, sp.Basic]],
    modules: Iterable[ModuleType],
    *,
    validate: Check | None = None,
    prove: Check | None = None,
) -> dict[str, sp.Basic]:
    """Return ``derive()``: from the shipped data or the user cache when the
    key matches, else derived afresh.

    ``validate(exprs)`` (optional) raises if loaded expressions are wrong; it
    runs on whatever is read, shipped or cached (a failure there re-derives,
    and replaces a user-cache file, with one warning). ``prove(exprs)``
    (default ``validate``) checks a fresh derivation; a failure there is a bug
    and propagates. A test compares shipped and cached against fresh.
    """
    modules = tuple(modules)
    if _RECORDS:
        exprs = _checked(derive(), prove or validate)
        for record in _RECORDS:
            record[name] = (modules, exprs)
        return exprs
    if not enabled():
        return _checked(derive(), prove or validate)
    shipped = _shipped(name, modules, validate)
    if shipped is not None:
        return shipped
    key = cache_key(name, modules)
    directory = cache_dir()
    if directory is None:
        _warn("kinsym: no home directory for the derivation cache (set "
              "KINSYM_CACHE_DIR); cache skipped", once=("home",))
        return _checked(derive(), prove or validate)
    path = directory / f"{name}-{key}.json"
    try:
        raw = _read(path)
        if raw is not None:
            return _validated(_parse(raw, name, key), validate)
    except _Unusable as exc:
        _warn(f"kinsym: cannot use the derivation cache {path} ({exc}); "
              "cache skipped", once=("use", str(path)))
        return _checked(derive(), prove or validate)
    except _Damaged as exc:
        _warn(f"kinsym: damaged derivation cache {path} ({exc}); re-derived "
              "and replaced")
    exprs = _checked(derive(), prove or validate)
    _write(path, name, key, exprs)
    return exprs


def _shipped(name: str, modules: tuple[ModuleType, ...],
             validate: Check | None) -> dict[str, sp.Basic] | None:
    """The shipped entry when its key is the current source's, else None."""
    path = SHIPPED_DIR / f"{name}.json"
    try:
        raw = _read(path)
        if raw is None:
            return None
        doc = _document(raw)
        key = source_key(name, modules)
        if doc.get("key") != key:
            return None  # the deriving source was edited: the user cache's turn
        return _validated(_parse(doc, name, key), validate)
    except (_Unusable, _Damaged) as exc:
        _warn(f"kinsym: the shipped derivation {path} is not usable ({exc}); "
              "using the derivation cache", once=("shipped", str(path)))
        return None


def _validated(exprs, validate):
    if validate is not None:
        try:
            validate(exprs)
        except Exception as exc:  # any failure: do not trust the file
            raise _Damaged(f"spot check failed: {exc}") from None
    return exprs


def _checked(exprs, validate):
    if validate is not None:
        validate(exprs)
    return exprs


# -- generated kernel code ---------------------------------------------------------


def generated_key(name: str, deriving: Iterable[str]) -> str:
    """The key of the generated kernels ``name``: the SHA-256 of the deriving
    modules' source files, read as text (nothing is imported, so a key check
    needs no sympy); "" when one of them has no source file."""
    h = hashlib.sha256(f"{name}\0".encode())
    for mod in deriving:
        spec = importlib.util.find_spec(mod)
        if spec is None or spec.origin is None:
            return ""
        with open(spec.origin, encoding="utf-8") as fh:
            h.update(mod.encode() + b"\0" + fh.read().encode())
    return h.hexdigest()[:24]


def generated_kernels(name: str, deriving: Iterable[str],
                      namespace: Callable[[str], object]) -> dict | None:
    """{kernel name: function} from the shipped generated code
    ``SHIPPED_DIR/<name>.py`` (written by ``scripts/derive_shipped.py`` with
    :func:`kinsym.derived.kernel_source`) while its key is
    :func:`generated_key` of ``deriving``, else None (the caller then
    lambdifies the derivation). ``namespace(n)`` gives the numeric function
    ``n`` that the printed code calls (numpy's ``sin``, ...)."""
    path = SHIPPED_DIR / f"{name}.py"
    if not path.is_file():
        return None
    spec = importlib.util.spec_from_file_location(f"kinsym._derived.{name}", path)
    if spec is None or spec.loader is None:
        return None
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)  # package code, written by derive_shipped.py
    if getattr(gen, "KEY", None) != generated_key(name, deriving):
        return None
    return gen.build(**{n: namespace(n) for n in gen.NAMES})
