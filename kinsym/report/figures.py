"""What a report figure draws, in plain text, to check its caption against.

A caption is formatted from the same variables as its figure
(:class:`~kinsym.report.records.Figure` ``legend`` and ``quantity``);
:func:`caption_problems` reads the drawn legend and y-axis label back from
the matplotlib figure and says where the caption and the figure disagree.
"""

from __future__ import annotations

import re

__all__ = ["plain", "legend_labels", "y_quantity", "caption_problems"]

_TEX = {r"\vartheta": "ϑ", r"\varphi": "φ", r"\theta": "θ", r"\sigma": "σ",
        r"\gamma": "γ", r"\beta": "β", r"\kappa": "κ", r"\rho": "ρ",
        r"\lambda": "λ", r"\mu": "μ", r"\times": "×", r"\log": "log ",
        r"\,": " "}


def plain(text: str) -> str:
    """matplotlib mathtext as plain Unicode: ``$\\varphi_1$`` -> φ1."""
    def math(m: re.Match) -> str:
        s = re.sub(r"\\math(?:rm|it)\{(\w+)\}", r"\1", m.group(1))
        for k in sorted(_TEX, key=len, reverse=True):
            s = s.replace(k, _TEX[k])
        s = re.sub(r"\\[a-zA-Z]+", "", s)
        s = re.sub(r"_\{(\w\w+)\}", r"_\1", s)  # gamma_{des} -> γ_des
        s = re.sub(r"_\{(\w)\}|_(\w)(?!\w)",  # varphi_1 -> φ1
                   lambda g: g.group(1) or g.group(2), s)
        return re.sub(r"[\^{}]", "", s).replace("'", "′")
    return " ".join(re.sub(r"\$([^$]*)\$", math, text).split())


def legend_labels(fig) -> list[str]:
    """Every legend entry drawn in ``fig`` (all axes), in plain text."""
    out = []
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is not None:
            out += [plain(t.get_text()) for t in leg.get_texts()]
    return out


def y_quantity(fig, axes: int = 0) -> str:
    """The y-axis label of ``fig.axes[axes]`` without its [unit]."""
    text = plain(fig.axes[axes].get_ylabel())
    return re.sub(r"\s*\[[^\]]*\]\s*$", "", text)


def caption_problems(f) -> list[str]:
    """Where a report Figure's caption and its drawing disagree (empty: none).

    - each declared legend key is in exactly one drawn legend entry, each
      drawn entry holds exactly one key, and the caption names every key;
    - a caption that names critical points (#k) names exactly those of the
      legend keys;
    - the declared quantity is the y-axis label and the caption names it.
    """
    out = []
    cap = f.caption
    if f.legend:
        drawn = legend_labels(f.figure)
        for k in f.legend:
            hits = [d for d in drawn if k in d]
            if len(hits) != 1:
                out.append(f"{f.name}: legend key {k!r} is in {len(hits)} drawn "
                           f"entries of {drawn}")
            if k not in cap:
                out.append(f"{f.name}: the caption does not name {k!r}")
        for d in drawn:
            keys = [k for k in f.legend if k in d]
            if len(keys) != 1:
                out.append(f"{f.name}: drawn legend entry {d!r} holds {len(keys)} "
                           f"of the keys {list(f.legend)}")
    named = set(re.findall(r"#\d+", cap))
    keyed = set(re.findall(r"#\d+", " ".join(f.legend)))
    if f.legend and named and named != keyed:
        out.append(f"{f.name}: the caption names {sorted(named)}, the legend "
                   f"{sorted(keyed)}")
    if f.quantity:
        y = y_quantity(f.figure)
        if y != f.quantity:
            out.append(f"{f.name}: quantity {f.quantity!r}, y axis {y!r}")
        if f.quantity.lower() not in cap.lower():
            out.append(f"{f.name}: the caption does not name {f.quantity!r}")
    return out
