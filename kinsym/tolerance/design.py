"""The design tool's tolerance block and the trapezoid's hardpoints."""

from __future__ import annotations

from kinsym.tolerance.mechanisms import (
    rack_mechanism,
    sixbar_mechanism,
    trapezoid_hardpoints,
)
from kinsym.tolerance.study import MAX_SAMPLES, monte_carlo, spec_for

__all__ = ["design_tolerance", "design_hardpoints", "cli_block", "MAX_SAMPLES",
           "rack_tolerance"]


def rack_tolerance(rp, tolerance: str, *, toe_set: bool = False,
                   samples: int = 20_000, seed: int = 0) -> dict:
    """``{"tolerance": {...}}`` for a :class:`kinsym.rack.RackAndPinion`: the
    Monte Carlo of the rack as built (:func:`rack_mechanism`: six hardpoints
    and both tie rods) under ``tolerance`` (an ISO 2768 class or a CSV/JSON
    file of +- mm on :data:`~kinsym.tolerance.derive_rack.RACK_HARDPOINTS`),
    as made or with both tie rods set at assembly (``toe_set``); the block of
    :func:`design_tolerance`, its table by
    :func:`~kinsym.tolerance.sensitivity_markdown`."""
    mech = rack_mechanism(rp, label="rack and pinion (built)")
    study = monte_carlo(mech, spec_for(mech, tolerance), toe_set=toe_set,
                        samples=samples, seed=seed)
    block = study.to_dict()
    block["mechanism"] = "rack and pinion (built)"
    return {"tolerance": block}


def design_tolerance(design, tolerance: str, *, toe_set: bool = False,
                     samples: int = 20_000, seed: int = 0) -> dict:
    """``{"tolerance": {...}}`` for a :class:`kinsym.design.VehicleDesign`:
    the Monte Carlo of its built focal six-bar (hardpoints A, S, D, P, Q and
    links SF, PF, QF) under ``tolerance`` (an ISO 2768 class such as
    'ISO2768-m', or a CSV/JSON file of +- mm), as made or with the right tie
    rod QF set at assembly (``toe_set``)."""
    mech = sixbar_mechanism(design.sixbar, design.wheelbase, design.phi1_deg,
                            "built six-bar")
    study = monte_carlo(mech, spec_for(mech, tolerance), toe_set=toe_set,
                        samples=samples, seed=seed)
    block = study.to_dict()
    block["mechanism"] = "focal six-bar (built)"
    return {"tolerance": block}


def design_hardpoints(design) -> dict[str, list[float]]:
    """``trapezoid.hardpoints_m`` of a design: K_L, K_R, A_L, A_R (m, [x, y];
    x lateral positive right, y forward, K_L = (-t/2, 0)) of its Sec. 2
    four-bar (the recommended candidate) at the design's kingpin track."""
    from types import SimpleNamespace

    c = design.choice  # a Candidate: symmetric, its DC is AB (a4 = a2)
    cp = SimpleNamespace(a1=c.a1, a2=c.a2, a3=c.a3, a4=getattr(c, "a4", c.a2),
                         beta_deg=c.beta_deg)
    return trapezoid_hardpoints(cp, design.track)


def cli_block(args, design=None, *, text: bool = False) -> dict | str:
    """The ``kinsym design`` hook: without ``design`` it checks the flags
    (``--tolerance``, ``--toe-set``, ``--tolerance-samples``) before any work
    and returns {}; with it, the ``tolerance`` block (or {} without
    ``--tolerance``); with ``text``, that block as lines for the text summary
    ('' without ``--tolerance``)."""
    from pathlib import Path

    from kinsym.errors import InputError, check_int
    from kinsym.tolerance.models import parse_class

    tol = getattr(args, "tolerance", None)
    if tol is None:
        if getattr(args, "toe_set", False):
            raise InputError("--toe-set needs --tolerance; allowed: --tolerance "
                             "ISO2768-f|m|c or a CSV/JSON file with --toe-set")
        return "" if text else {}
    samples = check_int("--tolerance-samples", args.tolerance_samples, 2,
                        MAX_SAMPLES)
    if design is None:
        if not Path(tol).is_file():
            parse_class(tol)
        return {}
    block = design_tolerance(design, tol, toe_set=args.toe_set, samples=samples)
    return _lines(block["tolerance"]) if text else block


def _lines(t: dict) -> str:
    from kinsym.fmt import fixed

    m = t["max_error_deg"]
    return (f"\ntolerance {t['class']} ({t['mode']}, {t['samples']} samples): max "
            "steering error p50 " + ", p95 ".join(
                fixed(m[k], 3) for k in ("p50", "p95"))
            + f", p99 {fixed(m['p99'], 3)}, max {fixed(m['max'], 3)} deg; sd at "
            f"left wheel {fixed(t['sd_at_left_wheel_deg'], 1)} deg: first order "
            f"{fixed(t['first_order_sd_deg'], 3)}, Monte Carlo "
            f"{fixed(t['monte_carlo_sd_deg'], 3)} deg")
