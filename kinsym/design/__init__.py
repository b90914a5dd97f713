"""Vehicle-level steering design (issue 6, beyond the paper).

>>> from kinsym.design import phi1_range_deg
>>> lo, hi = phi1_range_deg(0.46, 40.0)
>>> round(lo, 4), round(hi, 4)
(-40.0, 31.1914)
"""

from kinsym.design.output import markdown, text_summary, write_design
from kinsym.design.vehicle import (
    BALANCE_MAX,
    RULES,
    Candidate,
    VehicleDesign,
    design_vehicle,
    phi1_range_deg,
)

__all__ = ["BALANCE_MAX", "RULES", "Candidate", "VehicleDesign", "design_vehicle",
           "markdown", "phi1_range_deg", "text_summary", "write_design"]
