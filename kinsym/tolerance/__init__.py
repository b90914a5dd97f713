"""Tolerances of the built steering linkage (beyond the paper).

Layers: derive, derive_rack (sympy: the loops, the wanted angle of eq. 3a
as made, the steering error's partials by implicit differentiation; shipped
as ``tolerance-*.json``) -> mechanisms (the trapezoid of Sec. 2, the focal
six-bar of Sec. 3 and the rack and pinion of :mod:`kinsym.rack` as
hardpoints; batch
position analysis on the dyad kernel of :mod:`kinsym.linkage`; derived
sensitivity kernels) -> models (ISO 2768-1, CSV/JSON, distributions) ->
study (Monte Carlo, first-order RSS and worst case, ranking, adjustment,
lock band, robust choice) -> :func:`design_tolerance` (the design tool's
block); drive (the spherical four-bar drive of Sec. 4: derived partials
in its arcs and clockings, Monte Carlo of its maximum error).
"""

from kinsym.tolerance.design import design_hardpoints, design_tolerance, rack_tolerance
from kinsym.tolerance.drive import (
    DRIVE_NAMES,
    DriveStudy,
    drive_mechanism,
    drive_partials,
    drive_study,
)
from kinsym.tolerance.mechanisms import (
    KINDS,
    Mechanism,
    rack_mechanism,
    sixbar_mechanism,
    trapezoid_from_point,
    trapezoid_hardpoints,
)
from kinsym.tolerance.models import (
    CLASSES,
    ISO2768_ANGULAR_DEG,
    ISO2768_LINEAR_MM,
    ToleranceSpec,
    iso2768,
    read_tolerances,
)
from kinsym.tolerance.study import (
    ToleranceStudy,
    adjustment,
    loosest_class,
    monte_carlo,
    robust_choice,
    sensitivity_markdown,
    sensitivity_table,
    spec_for,
)

__all__ = ["DRIVE_NAMES", "DriveStudy", "drive_mechanism", "drive_partials",
           "drive_study",
           "CLASSES", "ISO2768_ANGULAR_DEG", "ISO2768_LINEAR_MM", "KINDS",
           "Mechanism", "ToleranceSpec", "ToleranceStudy", "adjustment",
           "design_hardpoints", "design_tolerance", "iso2768", "loosest_class",
           "monte_carlo", "rack_mechanism", "rack_tolerance", "read_tolerances",
           "robust_choice", "sensitivity_markdown", "sensitivity_table",
           "sixbar_mechanism", "spec_for", "trapezoid_from_point",
           "trapezoid_hardpoints"]
