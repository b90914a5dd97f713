"""On-disk cache of derived *expressions* (never of lambdified functions).

The key hashes the source of the deriving modules, the versions of sympy,
python-flint and kinsym, and the bundle's name, so editing a derivation or
upgrading sympy re-derives. ``KINSYM_NO_CACHE=1`` bypasses the cache;
``KINSYM_CACHE_DIR`` moves it (default ``~/.cache/kinsym``).
"""

from __future__ import annotations

import hashlib
import inspect
import json
import os
from collections.abc import Callable, Iterable
from pathlib import Path
from types import ModuleType

import sympy as sp

__all__ = ["cache_dir", "cache_key", "cached_expressions", "enabled"]

_FORMAT = 1


def enabled() -> bool:
    return os.environ.get("KINSYM_NO_CACHE", "") not in ("1", "true", "yes")


def cache_dir() -> Path:
    env = os.environ.get("KINSYM_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "kinsym"


def _versions() -> dict[str, str]:
    import flint

    import kinsym

    return {"sympy": sp.__version__, "flint": flint.__version__,
            "kinsym": kinsym.__version__, "format": str(_FORMAT)}


def cache_key(name: str, modules: Iterable[ModuleType]) -> str:
    h = hashlib.sha256(name.encode())
    for mod in modules:
        h.update(inspect.getsource(mod).encode())
    h.update(json.dumps(_versions(), sort_keys=True).encode())
    return h.hexdigest()[:24]


def _dump(exprs: dict[str, sp.Expr]) -> dict[str, str]:
    return {k: sp.srepr(v) for k, v in exprs.items()}


def _load(blob: dict[str, str]) -> dict[str, sp.Expr]:
    # srepr strings only name sympy classes; evaluate them in sympy's namespace
    ns = {k: getattr(sp, k) for k in dir(sp) if not k.startswith("_")}
    return {k: eval(v, {"__builtins__": {}}, ns) for k, v in blob.items()}  # noqa: S307


def cached_expressions(
    name: str,
    derive: Callable[[], dict[str, sp.Expr]],
    modules: Iterable[ModuleType],
) -> dict[str, sp.Expr]:
    """Return ``derive()``, loading it from disk when the key matches.

    The file holds sympy ``srepr`` strings, which round-trip exactly
    (assumptions included); a test compares cached against fresh.
    """
    if not enabled():
        return derive()
    key = cache_key(name, modules)
    path = cache_dir() / f"{name}-{key}.json"
    if path.exists():
        try:
            return _load(json.loads(path.read_text())["exprs"])
        except (ValueError, KeyError, SyntaxError, NameError, TypeError):
            pass  # a damaged file is re-derived and overwritten
    exprs = derive()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps({"key": key, "exprs": _dump(exprs)}))
        tmp.replace(path)
    except OSError:
        pass  # a read-only home still works, just without the cache
    return exprs
