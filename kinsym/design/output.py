"""Write a vehicle design as a one-page summary: design.md, design.png,
design.json (same dict as ``to_dict()``)."""

from __future__ import annotations

import json
from pathlib import Path

from kinsym.design.vehicle import VehicleDesign
from kinsym.errors import InputError

__all__ = ["write_design", "markdown", "text_summary"]


def _row(name, value, unit="", fmt=".4f"):
    v = f"{value:{fmt}}" if isinstance(value, float) else str(value)
    return f"| {name} | {v} | {unit} |"


def markdown(d: VehicleDesign) -> str:
    """The one-page summary: inputs, recommended linkage, six-bar, drive,
    candidates and the rules/assumptions."""
    c, out = d.choice, d.to_dict()
    L = [f"# Steering design: wheelbase {d.wheelbase:g} m, track {d.track:g} m, "
         f"max inner {d.max_inner_deg:g} deg", "", "![design](design.png)", "",
         "| quantity | value | unit |", "|---|---|---|",
         _row("rho = track / wheelbase (eq. 3b)", d.rho),
         _row("phi1 range", f"[{d.phi1_deg[0]:.4f}, {d.phi1_deg[1]:.4f}]", "deg"),
         _row("phi2 range", f"[{-d.phi1_deg[1]:.4f}, {-d.phi1_deg[0]:.4f}]", "deg"),
         _row("data points n", d.n),
         _row("critical points of z", len(d.synthesis.critical_points)),
         _row("recommended", c.label),
         _row("a1 (kingpin track)", c.a1, "m"), _row("a2 = a4", c.a2, "m"),
         _row("a3 (negative: crossed)", c.a3, "m"), _row("beta", c.beta_deg, "deg"),
         _row("structural error rms", c.rms_deg, "deg", ".5f"),
         _row("structural error max", c.max_deg, "deg", ".5f"),
         _row("four-bar balance (incl. a1)", c.fourbar_balance)]
    sb = out["sixbar"]
    if sb:
        L += [_row("six-bar s", sb["s"], "m"), _row("six-bar lambda", sb["lambda"]),
              *(_row(k, sb[k], "m") for k in "mnpqr"),
              _row("six-bar balance (incl. ground)", sb["balance"]),
              _row("transmission quality Q_l, Q_r (eq. 30)",
                   f"{sb['Q_l']:.4f}, {sb['Q_r']:.4f}"),
              _row("six-bar vs four-bar IO deviation", d.io_deviation_deg, "deg",
                   ".2e")]
    sp = out["spherical"]
    if sp:
        L += [_row("drive k (eq. 33)", sp["k"], "1/(m rad)"),
              _row("drive alpha1..alpha4", ", ".join(f"{sp[f'alpha{i}']:.3f}"
                                                     for i in range(1, 5)), "deg"),
              _row("drive theta0, gamma0", f"{sp['theta0']:.3f}, {sp['gamma0']:.3f}",
                   "deg"),
              _row("drive max / rms error", f"{sp['max_error_deg']:.4f} / "
                   f"{sp['rms_error_deg']:.4f}", "deg"),
              _row("drive transmission quality", sp["transmission_quality"])]
    alt = out.get("other_root")
    if alt and "error" not in alt:
        L += [_row("other lambda root: lambda, balance, min Q",
                   f"{alt['lambda']:.4f}, {alt['balance']:.3f}, "
                   f"{min(alt['Q_l'], alt['Q_r']):.4f}"),
              _row("other root: drive max error", alt["drive_max_error_deg"], "deg")]
    L += ["", "## Candidates", "",
          "| # | candidate | beta (deg) | a2 (m) | a3 (m) | rms (deg) | max (deg) "
          "| built balance |", "|---|---|---|---|---|---|---|---|"]
    for i, k in enumerate(d.candidates):
        L.append(f"| {i} | {k.label} | {k.beta_deg:.4f} | {k.a2:.4f} | {k.a3:.4f} | "
                 f"{k.rms_deg:.5f} | {k.max_deg:.5f} | {k.built_balance:.3f} |")
    L += ["", "## Rules and assumptions", ""] + [f"- {r}" for r in out["rules"]]
    L += [f"- note: {n}" for n in d.notes]
    return "\n".join(L) + "\n"


def text_summary(d: VehicleDesign, paths: list[Path] | None = None) -> str:
    c = d.choice
    L = [f"rho = {d.rho:.4f}, phi1 in [{d.phi1_deg[0]:.4f}, {d.phi1_deg[1]:.4f}] deg",
         f"recommended: {c.label}: a1 = {c.a1:.4f} m, a2 = a4 = {c.a2:.4f} m, "
         f"a3 = {c.a3:.4f} m, beta = {c.beta_deg:.4f} deg",
         f"structural error: rms {c.rms_deg:.5f} deg, max {c.max_deg:.5f} deg"]
    if d.sixbar is not None:
        sb = d.sixbar
        L.append(f"focal six-bar: lambda = {sb.lambda_:.4f}, m n p q r = "
                 + " ".join(f"{v:.4f}" for v in sb.lengths().values())
                 + f" m, balance {sb.balance():.3f}")
    if d.spherical is not None:
        L.append(f"spherical drive: max error {d.spherical.max_error_deg:.4f} deg, "
                 f"quality {d.spherical.quality:.4f}")
    L += [f"wrote {p}" for p in paths or []]
    return "\n".join(L)


def write_design(d: VehicleDesign, out_dir: str | Path) -> list[Path]:
    """Write design.md, design.png and design.json into ``out_dir``."""
    import matplotlib.pyplot as plt

    from kinsym.plotting.design import plot_design

    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"out={str(out)!r}: {exc.strerror}; allowed: a writable "
                         "directory") from None
    paths = [out / "design.md", out / "design.png", out / "design.json"]
    paths[0].write_text(markdown(d))
    fig, _axes = plot_design(d, name=None)
    fig.savefig(paths[1], dpi=120)
    plt.close(fig)
    paths[2].write_text(json.dumps(d.to_dict(), indent=2))
    return paths
