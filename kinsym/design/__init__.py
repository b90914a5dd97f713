"""Vehicle-level steering design (beyond the paper).

>>> from kinsym.design import phi1_range_deg
>>> lo, hi = phi1_range_deg(0.46, 40.0)
>>> round(lo, 4), round(hi, 4)
(-40.0, 31.1914)

The names below are imported on first use (PEP 562): ``kinsym chart`` reads
the input rule (:mod:`~kinsym.design.limits`) and the steering range
(:mod:`~kinsym.design.steering_range`) without the design pipeline, and so
without sympy.
"""

import sys
import types

# the files a design is written to (write_design, markdown, text_summary) are a
# face above plotting: kinsym.exports.design
__all__ = ["BALANCE_MAX", "RULES", "STAGES", "Buildability", "Candidate",
           "DesignRefusal", "Target", "VehicleDesign", "VehicleDims",
           "buildability", "design_vehicle", "parse_target", "phi1_range_deg",
           "range_for_max_inner", "rules"]

# public name -> the submodule that defines it
_HOME = {"Buildability": "buildability", "VehicleDims": "metrics",
         "phi1_range_deg": "steering_range", "range_for_max_inner": "steering_range",
         "Target": "targets", "parse_target": "targets",
         **dict.fromkeys(("BALANCE_MAX", "RULES", "STAGES", "Candidate",
                          "DesignRefusal", "VehicleDesign", "design_vehicle",
                          "rules"), "vehicle")}


def __getattr__(name: str):
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import kinsym.design.buildability
    import kinsym.design.metrics
    import kinsym.design.steering_range
    import kinsym.design.targets
    import kinsym.design.vehicle  # noqa: F401

    return getattr(sys.modules[f"{__name__}.{_HOME[name]}"], name)


class _Package(types.ModuleType):
    """The package, whose public ``buildability`` is the function of that
    name: importing the submodule ``buildability`` binds it here, and must
    not replace the function (as the eager import it replaces did not)."""

    @property
    def buildability(self):
        import kinsym.design.buildability  # noqa: F401

        return sys.modules[f"{__name__}.buildability"].buildability

    @buildability.setter
    def buildability(self, value) -> None:
        pass  # the submodule stays reachable as kinsym.design.buildability


sys.modules[__name__].__class__ = _Package
