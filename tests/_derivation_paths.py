"""The fresh, shipped and cached paths of a section's derivation (Secs. 3 and
4), shared by their tests: ``module`` has ``derivation()`` (cached) and
``_derive()``."""

from __future__ import annotations

import pytest

from kinsym import cache


def fresh(module):
    """The fresh path: KINSYM_NO_CACHE=1 derives and validates."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("KINSYM_NO_CACHE", "1")
        module.derivation.cache_clear()
        try:
            return module.derivation()
        finally:
            module.derivation.cache_clear()


def check_cached_path(module, name: str, fresh_obj, tmp_path, monkeypatch) -> None:
    """Shipped: loaded, spot-checked and equal to the fresh one, with the user
    cache untouched. User cache (no shipped entry matches, as after an edit of
    the deriving source): written, then loaded from disk; both validate and
    equal the fresh one."""
    monkeypatch.setenv("KINSYM_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("KINSYM_NO_CACHE", raising=False)

    def no_derivation():
        raise AssertionError("the shipped derivation must be used")

    monkeypatch.setattr(module, "_derive", no_derivation)
    module.derivation.cache_clear()
    try:
        shipped = module.derivation()
    finally:
        module.derivation.cache_clear()
    assert shipped.exprs() == fresh_obj.exprs() and not list(tmp_path.iterdir())

    monkeypatch.setattr(cache, "SHIPPED_DIR", tmp_path / "none")
    monkeypatch.setattr(module, "_derive", lambda: fresh_obj)
    try:
        written = module.derivation()  # writes the cache, validates
        assert len(list(tmp_path.glob(f"{name}-*.json"))) == 1
        module.derivation.cache_clear()
        loaded = module.derivation()  # loads from disk, validates
    finally:
        module.derivation.cache_clear()
    assert loaded is not fresh_obj
    loaded.validate()
    for obj in (written, loaded):
        assert obj.exprs() == fresh_obj.exprs()
