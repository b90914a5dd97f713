"""A figure's manifest: what it says and what it draws, as small JSON.

A committed picture (``docs/*.png``, a notebook's inline PNG) goes stale when
the code that drew it changes, and pixels are no way to tell: they differ
between machines. The manifest is what a reader reads off the picture:
the titles, axis labels and scales, legend entries and annotations, and
every line's, mesh's and contour set's data, sampled at up to ``points``
places and quantised to ``digits`` significant digits of its own span.
:func:`manifest_problems` compares two manifests: texts with
:func:`kinsym.fmt.agree` (a printed decimal may move by one unit in its last
place), data within one quantum (so a value on a rounding boundary cannot flip
the verdict).

In IPython, :func:`register_ipython` (called by :func:`house_style`) adds the
manifest to every displayed figure as the output type :data:`MIME`, which
JupyterLab, nbconvert and code hosts do not show and the notebooks' output
check compares.
"""

from __future__ import annotations

import math

import numpy as np

from kinsym.fmt import disagreements

__all__ = ["MIME", "KIND", "figure_manifest", "manifest_problems",
           "register_ipython"]

MIME = "application/vnd.kinsym.figure-manifest+json"
KIND = "kinsym figure manifest"
POINTS = 25  # samples per array
DIGITS = 3  # significant digits of an array's span


def _quantise(values, points: int = POINTS, digits: int = DIGITS) -> dict:
    """Up to ``points`` evenly spaced samples of ``values`` as integer multiples
    of ``step`` = 10^(floor(log10(max|v|)) - digits + 1), written as one
    string of integers ("nan" for NaN/masked: compact in a notebook's JSON)."""
    v = np.ma.filled(np.ma.masked_invalid(np.ma.asarray(values, dtype=float)
                                          .ravel()), np.nan)
    n = int(v.size)
    idx = np.unique(np.linspace(0, n - 1, min(n, points)).round().astype(int)) \
        if n else np.array([], dtype=int)
    s = v[idx]
    finite = s[np.isfinite(s)]
    big = float(np.max(np.abs(finite))) if finite.size else 0.0
    step = 10.0 ** (math.floor(math.log10(big)) - digits + 1) if big > 0 else 1.0
    return {"n": n, "step": step,
            "q": " ".join("nan" if not np.isfinite(x) else str(int(round(x / step)))
                          for x in s)}


def _ints(q: str) -> list[int | None]:
    return [None if t == "nan" else int(t) for t in q.split()]


def _texts(ax, skip: set[int]) -> list[str]:
    return [t.get_text() for t in ax.texts
            if t.get_visible() and t.get_text().strip() and id(t) not in skip]


def _axes(ax) -> dict:
    from matplotlib.collections import PathCollection, QuadMesh
    from matplotlib.contour import ContourSet

    titles = [ax.get_title(loc) for loc in ("left", "center", "right")]
    out = {"title": " | ".join(t for t in titles if t),
           "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
           "xscale": ax.get_xscale(), "yscale": ax.get_yscale()}
    if hasattr(ax, "get_zlabel"):
        out["zlabel"] = ax.get_zlabel()
    if ax.get_label() == "<colorbar>":
        out["colorbar"] = True
    leg = ax.get_legend()
    out["legend"] = [t.get_text() for t in leg.get_texts()] if leg else []
    skip: set[int] = set()
    data = []
    for c in ax.collections:
        if isinstance(c, ContourSet):
            skip.update(id(t) for t in getattr(c, "labelTexts", []))
            data.append({"contour": True, "levels": _quantise(c.levels)})
        elif isinstance(c, QuadMesh):
            data.append({"mesh": list(np.shape(c.get_array())),
                         "values": _quantise(c.get_array())})
        elif isinstance(c, PathCollection):
            off = np.asarray(c.get_offsets())
            if off.size:
                data.append({"points": c.get_label(), "x": _quantise(off[:, 0]),
                             "y": _quantise(off[:, 1])})
    out["texts"] = _texts(ax, skip)
    lines = []
    for ln in ax.get_lines():
        if not ln.get_visible():
            continue
        item = {"label": ln.get_label() if not ln.get_label().startswith("_")
                else "", "x": _quantise(ln.get_xdata()),
                "y": _quantise(ln.get_ydata())}
        if hasattr(ln, "get_data_3d"):
            item["z"] = _quantise(ln.get_data_3d()[2])
        lines.append(item)
    out["lines"] = lines
    out["collections"] = data
    return out


def figure_manifest(fig) -> dict:
    """The manifest of ``fig`` (JSON-ready): suptitle, figure texts and one
    entry per axes (colorbars included, in the figure's order)."""
    sup = getattr(fig, "_suptitle", None)
    return {"kind": KIND,
            "suptitle": sup.get_text() if sup is not None else "",
            "texts": [t.get_text() for t in fig.texts
                      if t is not sup and t.get_text().strip()],
            "axes": [_axes(ax) for ax in fig.axes]}


def _compare(path: str, a, b, out: list[str]) -> None:
    if isinstance(a, dict) and "q" in a and isinstance(b, dict) and "q" in b:
        qa, qb = _ints(a["q"]), _ints(b["q"])
        if a["n"] != b["n"] or len(qa) != len(qb):
            out.append(f"{path}: {a['n']} points -> {b['n']}")
            return
        tol = 1.01 * max(a["step"], b["step"])
        for i, (x, y) in enumerate(zip(qa, qb, strict=True)):
            if (x is None) != (y is None) or (
                    x is not None and abs(x * a["step"] - y * b["step"]) > tol):
                out.append(f"{path}[{i}]: {x} x {a['step']:g} -> "
                           f"{y} x {b['step']:g}")
                return
        return
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}.{k}: {'added' if k in b else 'removed'}")
            else:
                _compare(f"{path}.{k}", a[k], b[k], out)
        return
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} items -> {len(b)}: {a!r} -> {b!r}"[:300])
            return
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _compare(f"{path}[{i}]", x, y, out)
        return
    if isinstance(a, str) and isinstance(b, str):
        if disagreements(a, b):
            out.append(f"{path}: {a!r} -> {b!r}")
        return
    if a != b:
        out.append(f"{path}: {a!r} -> {b!r}")


def manifest_problems(expected: dict, actual: dict) -> list[str]:
    """How ``actual`` differs from ``expected`` (empty: the same picture, to
    the manifest's resolution), one line per difference."""
    out: list[str] = []
    _compare("figure", expected, actual, out)
    return out


def register_ipython() -> bool:
    """Add :data:`MIME` (the manifest) to every matplotlib figure IPython
    displays; a no-op outside IPython. True when registered."""
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    ip = get_ipython()
    if ip is None or not hasattr(ip, "display_formatter"):
        return False
    formatters = ip.display_formatter.formatters
    if MIME not in formatters:
        from IPython.core.formatters import JSONFormatter

        class ManifestFormatter(JSONFormatter):
            format_type = MIME

        formatters[MIME] = ManifestFormatter(parent=ip.display_formatter)
    from matplotlib.figure import Figure

    formatters[MIME].for_type(Figure, figure_manifest)
    return True
