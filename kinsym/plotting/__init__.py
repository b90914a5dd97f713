"""Plot helpers in one house style: ``plot_<what>(..., ax=None) -> (fig, ax)``.

Shared pieces for every figure module: :func:`cp_color` (one colour per
critical-point index), :func:`label` / :data:`SYMBOLS` (the paper's symbols,
units in brackets), :func:`fit_title`, :func:`save` (200 dpi PNG + SVG) and
:func:`figure_problems` (unlabelled axes, overlapping or cut-off text).
"""

from kinsym.plotting.style import (
    COLORS,
    PNG_DPI,
    SYMBOLS,
    cp_color,
    figure_problems,
    finish,
    fit_title,
    house_style,
    label,
    new_axes,
    save,
    sym,
)

__all__ = ["COLORS", "PNG_DPI", "SYMBOLS", "cp_color", "figure_problems", "finish",
           "fit_title", "house_style", "label", "new_axes", "save", "sym"]
