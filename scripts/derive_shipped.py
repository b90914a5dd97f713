"""Write the derivations shipped with the package, ``kinsym/_derived/*.json``
and the kernels' generated numeric code (Sec. 2's ``fourbar_kernels.py``, the
steering range's ``design_kernels.py``).

Every cached entry is derived afresh and proven (``kinsym.cache.recording``),
then written as data (``kinsym.cache.shipped_document``), keyed by the
source of its deriving modules. At run time a shipped entry is used while that
source is unchanged; after an edit the user cache takes over until this script
runs again (the generated kernels are then lambdified afresh, with sympy).

    python scripts/derive_shipped.py          # (re)write kinsym/_derived/
    python scripts/derive_shipped.py --check  # exit 1 unless they are current
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from kinsym import cache


def fresh_documents() -> dict[str, dict]:
    """{name: shipped document} of every entry, from a fresh derivation."""
    from kinsym.design import derive as design
    from kinsym.design import derive_metrics as design_metrics
    from kinsym.focal import derivation as focal
    from kinsym.fourbar import derivation as fourbar
    from kinsym.fourbar import derive_bound, kernels
    from kinsym.minimax import derive as minimax
    from kinsym.rack import derivation as rack
    from kinsym.refine import derive as refine
    from kinsym.spherical import derivation as spherical
    from kinsym.tolerance import derive as tolerance
    from kinsym.tolerance import derive_rack as tolerance_rack

    loaders = (fourbar.fourbar_derivation, kernels.octic_cse,
               derive_bound.data_bound, focal.derivation,
               spherical.derivation, design.range_expressions,
               design_metrics.metric_expressions, refine.sensitivities, rack.derivation,
               minimax.minimax_derivation, tolerance.trapezoid, tolerance.sixbar,
               tolerance_rack.rack)
    for load in loaders:
        load.cache_clear()
    with cache.recording() as record:
        for load in loaders:
            load()
    for load in loaders:
        load.cache_clear()
    return {name: cache.shipped_document(name, modules, exprs)
            for name, (modules, exprs) in sorted(record.items())}


GENERATED = "fourbar_kernels.py"  # the Sec. 2 kernels' numeric code


def generated_text() -> str:
    """The generated numeric code of the Sec. 2 kernels, from the derivation
    (:func:`kinsym.fourbar.lambdified.generated_source`)."""
    from kinsym.fourbar import kernels, lambdified

    return lambdified.generated_source(kernels.generated_key(), kernels.mp_dispatch())


def generated_texts() -> dict[str, str]:
    """{file name: text} of every generated kernel module: Sec. 2's, and the
    others printed by :func:`kinsym.derived.kernel_source`."""
    from kinsym.derived import kernel_source
    from kinsym.design import steering_range

    out = {GENERATED: generated_text()}
    for mod, origin in ((steering_range, "kinsym.design.derive"),):
        key = cache.generated_key(mod.GENERATED, mod.DERIVING)
        out[f"{mod.GENERATED}.py"] = kernel_source(key, mod.fresh_kernels(), origin)
    return out


def _text(doc: dict) -> str:
    return json.dumps(doc, sort_keys=True, separators=(",", ":")) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="compare with kinsym/_derived/ instead of writing")
    args = parser.parse_args(argv)
    directory = cache.SHIPPED_DIR
    docs = fresh_documents()
    if args.check:
        stale = []
        for name, doc in docs.items():
            path = directory / f"{name}.json"
            old = json.loads(path.read_text()) if path.is_file() else {}
            if {k: v for k, v in old.items() if k != "sympy"} \
                    != {k: v for k, v in doc.items() if k != "sympy"}:
                stale.append(name)
        extra = sorted(p.stem for p in directory.glob("*.json")
                       if p.stem not in docs)
        for name, text in generated_texts().items():
            code = directory / name
            if not code.is_file() or code.read_text() != text:
                stale.append(name)
        if stale or extra:
            print("kinsym/_derived/ is not the fresh derivation (stale: "
                  f"{stale}, unknown: {extra}); run scripts/derive_shipped.py",
                  file=sys.stderr)
            return 1
        return 0
    directory.mkdir(exist_ok=True)
    for path in directory.glob("*.json"):
        if path.stem not in docs:
            path.unlink()
    for name, doc in docs.items():
        Path(directory / f"{name}.json").write_text(_text(doc))
        print(f"wrote {directory.name}/{name}.json ({doc['key']})")
    for name, text in generated_texts().items():
        (directory / name).write_text(text)
        print(f"wrote {directory.name}/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
