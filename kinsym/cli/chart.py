"""``kinsym chart``: design charts of the optimum steering four-bar."""

from __future__ import annotations

from pathlib import Path

from kinsym.cli.help import add_json, add_out, add_quiet, subcommand
from kinsym.errors import InputError, check_int, collect
from kinsym.export import atomic_folder, check_out_dir

__all__ = ["register", "run", "summary"]


def register(sub) -> None:
    # the domain: imported here, so that importing kinsym.cli stays cheap
    from kinsym.charts.chart import N_RANGE
    from kinsym.charts.grid import COUNT_MAX
    from kinsym.design.limits import RHO_RANGE

    p = subcommand(
        sub, "chart",
        help="design charts of the optimum four-bar over (rho, max inner angle)",
        description="Synthesize the global optimum of Sec. 2.3 on a grid of rho "
        "and maximum inner-wheel angle m (range lo = -m, hi where phi2 = m) and "
        "write chart.csv and one PNG per quantity (beta, a2, max_err, rms_err). "
        "A valid cell is one where 'kinsym design' succeeds. With --scheduler "
        "the cells are synthesized on a Dask cluster (optional extra "
        "kinsym[dask]).",
    )
    spec = f"START:STOP:COUNT (COUNT 2..{COUNT_MAX}) or one value"
    p.add_argument("--rho", default="0.3:0.8:101",
                   help="b/a values (dimensionless, eq. 3b), in "
                   f"[{RHO_RANGE[0]:g}, {RHO_RANGE[1]:g}] (as for kinsym "
                   f"design): {spec}")
    p.add_argument("--max-inner", dest="max_inner", default="30:50:41",
                   help=f"maximum inner-wheel angles in degrees, in (0, 89): {spec}")
    p.add_argument("--n", default="40",
                   help=f"data points per cell, uniform in phi1, "
                   f"{N_RANGE[0]}..{N_RANGE[1]} (kinsym design needs >= "
                   f"{N_RANGE[0]})")
    add_out(p, "output folder for chart.csv and chart_<quantity>.png",
            default="build/chart")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="Dask scheduler to run the cells on (needs kinsym[dask]); "
                   "none: run on this machine")
    p.add_argument("--workers", type=int, default=1,
                   help="threads on this machine (without --scheduler)")
    add_quiet(p)
    add_json(p, "print paths and counts as JSON")
    p.set_defaults(run=run)


def _n(text: str) -> int:
    from kinsym.charts.chart import N_RANGE

    try:
        return int(text)
    except ValueError:
        raise InputError(f"--n={text!r} is not an integer; allowed: an integer in "
                         f"[{N_RANGE[0]}, {N_RANGE[1]}]") from None


def run(args) -> dict | str:
    from kinsym.charts.chart import N_RANGE, QUANTITIES, design_chart, write_csv
    from kinsym.charts.grid import check_values, parse_spec

    rho, max_inner, n = collect([(parse_spec, "--rho", args.rho),
                                 (parse_spec, "--max-inner", args.max_inner),
                                 (_n, args.n)])
    check_values(rho, max_inner, names=("--rho", "--max-inner"))
    check_int("--n", n, *N_RANGE)
    out = check_out_dir("--out", args.out)  # before the computation
    from kinsym.progress import Progress

    if args.workers < 1:
        raise InputError(f"--workers={args.workers} is out of range; allowed: "
                         "an integer >= 1")
    client = None
    if args.scheduler is not None:
        from kinsym.fourbar.distributed import connect

        client = connect(args.scheduler, name="--scheduler")
    cells = rho.size * max_inner.size
    try:
        with Progress(cells, "chart", quiet=args.quiet, unit="cell") as bar:
            data = design_chart(rho, max_inner, n,
                                workers=args.workers, client=client, progress=bar)
    finally:
        if client is not None:
            client.close()
    with atomic_folder(out) as tmp:
        write_csv(data, tmp / "chart.csv")
        _write_figures(data, tmp)
    csv_path = out / "chart.csv"
    figs = {q: out / f"chart_{q}.png" for q in QUANTITIES}
    info = {"csv": str(csv_path), "figures": {q: str(p) for q, p in figs.items()},
            "grid": list(data.shape), "points": int(data.valid.size),
            "valid": int(data.valid.sum()), "masked": data.masked_counts(),
            "n": data.n}
    return info if args.json else summary(data, info)


def _write_figures(data, out: Path) -> dict[str, Path]:
    import matplotlib.pyplot as plt

    from kinsym.charts.chart import QUANTITIES
    from kinsym.plotting.charts import plot_design_chart

    paths = {}
    for q in QUANTITIES:
        fig, _ax = plot_design_chart(data, q)
        paths[q] = out / f"chart_{q}.png"
        fig.savefig(paths[q])
        plt.close(fig)
    return paths


def summary(data, info: dict) -> str:
    from kinsym.charts.chart import QUANTITIES

    """A few lines: grid, valid cells, value ranges over valid cells, paths."""
    R, M = data.shape
    lines = [f"design chart: {R} rho x {M} max-inner = {R * M} cells, n = {data.n}; "
             f"{info['valid']} valid"]
    if info["masked"]:
        lines.append("masked: " + ", ".join(f"{k} {v}"
                                            for k, v in info["masked"].items()))
    if info["valid"]:
        for q, (_field, label) in QUANTITIES.items():
            v = data.quantity(q)
            lines.append(f"  {label}: {float(v.min()):.4f} .. {float(v.max()):.4f}")
    lines.append(f"wrote {info['csv']} and {len(info['figures'])} PNGs in "
                 f"{Path(info['csv']).parent}")
    return "\n".join(lines)
