"""One explorer frame as plain data: synthesis, text table and figures.

``explore`` is what the widgets call on every slider change; it is a pure
function of (rho, lo, hi, n) so notebooks and tests can use it directly.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from kinsym.fourbar import FourBarSynthesis, synthesize

__all__ = ["ExplorerState", "explore"]


@dataclass
class ExplorerState:
    """Result of :func:`explore` (angles in degrees, lengths in a1)."""

    rho: float
    lo_deg: float
    hi_deg: float
    n: int
    result: FourBarSynthesis
    roots: list[float]  # distinct real roots y of the octic (16), ascending
    table: list[str]  # rows of FourBarSynthesis.table()
    global_minimum_index: int | None  # index into result.critical_points
    figures: dict = field(default_factory=dict)  # name -> matplotlib Figure
    note: str = ""

    @property
    def optimum(self):
        """The global optimum's CriticalPoint, or None."""
        i = self.global_minimum_index
        return None if i is None else self.result.critical_points[i]

    def close(self) -> None:
        """Close the figures (pyplot keeps every open figure alive)."""
        import matplotlib.pyplot as plt

        for fig in self.figures.values():
            plt.close(fig)
        self.figures = {}


def _distinct(values: list[float], tol: float = 1e-9) -> list[float]:
    out: list[float] = []
    for v in sorted(values):
        if not out or abs(v - out[-1]) > tol * (1 + abs(v)):
            out.append(v)
    return out


def explore(rho: float, lo: float, hi: float, n: int = 40, *,
            digits: int | None = None, draw: bool = True) -> ExplorerState:
    """Synthesize (Sec. 2.3) and picture the steering four-bar for one setting.

    Parameters
    ----------
    rho : b/a (eq. 3b), 0 < rho <= 10.
    lo, hi : phi1 range in degrees, -90 < lo < 0 < hi < acot(rho).
    n : data points, uniform in phi1, ends included (>= 3).
    digits : None = the float64 route (interactive), else the high-precision
        route at that many digits (the real-root count is proven on both).
    draw : also build the figures "linkage" (global optimum, Fig. 3, at
        phi1 = 0 and phi1 = hi), "errors" (Fig. 4 analogue) and "octic".

    Raises InputError (from synthesize) for values outside those ranges.
    """
    res = synthesize(rho, (lo, hi), n, digits=digits)
    gm = res.global_minimum_index
    note = "" if gm is not None else ("no assemblable minimum over this range; "
                                      "no linkage drawn")
    state = ExplorerState(
        rho=res.problem.rho, lo_deg=res.problem.lo_deg, hi_deg=res.problem.hi_deg,
        n=res.problem.n, result=res,
        roots=_distinct([c.y for c in res.critical_points]),
        table=res.table().splitlines(), global_minimum_index=gm, note=note)
    if draw:
        state.figures = _figures(state)
    return state


def _figures(state: ExplorerState) -> dict:
    import matplotlib.pyplot as plt

    from kinsym.plotting.fourbar import (
        plot_fourbar,
        plot_octic,
        plot_structural_errors,
    )
    from kinsym.plotting.style import house_style

    figs = {}
    cp = state.optimum
    if cp is not None:  # Fig. 3 straight ahead and at the right-turn end
        house_style()
        fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.2))
        for ax, p1 in zip(axes, (0.0, state.hi_deg), strict=True):
            plot_fourbar(cp.x, cp.y, p1, ax=ax)
            ax.title.set_fontsize(8)
        figs["linkage"] = fig
    if any(c.usable for c in state.result.critical_points):
        figs["errors"] = plot_structural_errors(state.result)[0]
    figs["octic"] = plot_octic(state.result)[0]
    return figs
