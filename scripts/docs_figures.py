"""Write the README's pictures into docs/ (modest size): what ``kinsym design``,
``kinsym chart`` and the explorer give.

    python scripts/docs_figures.py [OUT_DIR]      # default docs/
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from kinsym.charts import design_chart  # noqa: E402
from kinsym.design import design_vehicle  # noqa: E402
from kinsym.explorer import explore  # noqa: E402
from kinsym.plotting.charts import plot_design_chart  # noqa: E402
from kinsym.plotting.design import animate_design, plot_design  # noqa: E402

DPI = 72


def main(out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    d = design_vehicle(2.6, 1.2, 45.0)
    fig, _ = plot_design(d, name=None)
    paths.append(out / "design.png")
    fig.savefig(paths[-1], dpi=DPI)
    plt.close(fig)
    paths.append(animate_design(d, out / "design.gif", frames=24, dpi=60))
    chart = design_chart(*(list(v) for v in ([0.3 + 0.05 * i for i in range(11)],
                                             [30.0 + 2.0 * j for j in range(11)])))
    fig, _ = plot_design_chart(chart, "max_err")
    paths.append(out / "chart.png")
    fig.savefig(paths[-1], dpi=DPI)
    plt.close(fig)
    state = explore(0.46, -40.0, 31.1918, 40)
    paths.append(out / "explorer_errors.png")
    state.figures["errors"].savefig(paths[-1], dpi=DPI)
    state.close()
    return paths


if __name__ == "__main__":
    for p in main(Path(sys.argv[1] if len(sys.argv) > 1 else "docs")):
        print(f"wrote {p} ({p.stat().st_size // 1024} KiB)")
