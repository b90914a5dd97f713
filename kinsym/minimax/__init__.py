"""Beyond the paper: a certified global minimax optimum of the steering
four-bar (Sec. 2) over a stated design box, with a proof log and its checker.

>>> from kinsym.minimax import certify_minimax, verify_log
>>> cert = certify_minimax(0.46, (-40, 31.1918), beta_deg=(60, 75), a2=(3.8, 3.8))
>>> cert.lower_deg <= cert.upper_deg and cert.closed
True
>>> verify_log(cert.log()).upper_deg == cert.upper_deg
True
"""

from kinsym.minimax.certify import (
    DEFAULT_BOX,
    TOL_DEG,
    MinimaxCertificate,
    certify_minimax,
)
from kinsym.minimax.rack import RackMinimaxCertificate, certify_rack_minimax
from kinsym.minimax.upper import RangeBound, range_bound
from kinsym.minimax.verify import (
    ProofFailure,
    ProofLogError,
    Verified,
    verify_file,
    verify_log,
)

__all__ = [
    "DEFAULT_BOX", "TOL_DEG", "MinimaxCertificate", "ProofFailure",
    "ProofLogError", "RackMinimaxCertificate", "RangeBound", "Verified",
    "certify_minimax", "certify_rack_minimax", "range_bound",
    "verify_file", "verify_log",
]
