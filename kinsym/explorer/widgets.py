"""ipywidgets front end of :func:`kinsym.explorer.state.explore`.

Sliders for rho, lo, hi and n drive ``ipywidgets.interactive_output``; every
change re-runs explore (float64 path, ~10 ms) and redraws. The hi slider's
upper end follows acot(rho), where the inner wheel reaches 90 deg.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from kinsym.errors import InputError
from kinsym.explorer.state import ExplorerState, explore
from kinsym.fourbar import phi1_upper_limit_deg
from kinsym.fourbar.paper import DUDITA

__all__ = ["Explorer", "make_widgets", "DEFAULTS", "RANGES", "hi_top"]

# the paper's example (Sec. 2.4.1 with Sec. 4.1's range end)
DEFAULTS = {"rho": DUDITA["rho"], "lo": DUDITA["phi1_deg"][0],
            "hi": DUDITA["phi1_deg"][1], "n": DUDITA["n"]}
_HI_MARGIN = 0.01  # deg below acot(rho): the open end of the hi range
# slider name -> (description, lower end, upper end); hi's upper end follows rho
RANGES = {"rho": ("rho = b/a", 0.05, 2.0), "lo": ("lo (deg)", -85.0, -1.0),
          "hi": ("hi (deg)", 1.0, None), "n": ("n", 3, 400)}


def hi_top(rho: float) -> float:
    """The upper end of the hi slider: just below acot(rho) (deg)."""
    return phi1_upper_limit_deg(rho) - _HI_MARGIN


@dataclass
class Explorer:
    """The widget tree (``box``) and the last frame drawn."""

    box: object  # ipywidgets.VBox: display(explorer.box)
    sliders: dict  # name -> slider widget
    output: object  # ipywidgets.Output from interactive_output
    last_state: ExplorerState | None = None
    last_error: str | None = None
    history: list = field(default_factory=list)  # (rho, lo, hi, n) per redraw


def make_widgets(rho: float = DEFAULTS["rho"], lo: float = DEFAULTS["lo"],
                 hi: float = DEFAULTS["hi"], n: int = DEFAULTS["n"]) -> Explorer:
    """Sliders (rho: b/a; lo, hi: degrees; n: points) and a live output."""
    import ipywidgets as w
    import matplotlib.pyplot as plt
    from IPython.display import display

    top = hi_top(rho)
    R = RANGES
    sliders = {
        "rho": w.FloatSlider(value=rho, min=R["rho"][1], max=R["rho"][2],
                             step=0.01, description=R["rho"][0],
                             readout_format=".2f", continuous_update=False),
        "lo": w.FloatSlider(value=lo, min=R["lo"][1], max=R["lo"][2], step=0.1,
                            description=R["lo"][0], continuous_update=False),
        "hi": w.FloatSlider(value=min(hi, top), min=R["hi"][1], max=top,
                            step=0.1, description=R["hi"][0],
                            readout_format=".4f", continuous_update=False),
        "n": w.IntSlider(value=n, min=R["n"][1], max=R["n"][2], step=1,
                         description=R["n"][0], continuous_update=False),
    }

    def follow_rho(change) -> None:  # keep hi inside (0, acot(rho))
        sliders["hi"].max = hi_top(change["new"])

    sliders["rho"].observe(follow_rho, names="value")
    ex = Explorer(box=None, sliders=sliders, output=None)

    def redraw(rho, lo, hi, n) -> None:
        ex.history.append((rho, lo, hi, n))
        try:
            state = explore(rho, lo, hi, n)
        except InputError as exc:
            ex.last_error = str(exc)
            print(f"input error: {exc}")
            return
        ex.last_error = None
        if ex.last_state is not None:
            ex.last_state.close()
        ex.last_state = state
        print("\n".join(state.table))
        if state.note:
            print(state.note)
        for fig in state.figures.values():
            display(fig)
            plt.close(fig)

    ex.output = w.interactive_output(redraw, sliders)
    ex.box = w.VBox([w.HBox([sliders["rho"], sliders["n"]]),
                     w.HBox([sliders["lo"], sliders["hi"]]), ex.output])
    return ex
