"""kinsym: symbolic-first kinematic synthesis of steering mechanisms.

Reproduces and extends Yao & Angeles, *The Kinematic Synthesis of Steering
Mechanisms*: the steering four-bar (Sec. 2), its focal six-bar (Sec. 3) and
the spherical drive (Sec. 4).
"""

__version__ = "0.1.0"

from kinsym.errors import InputError, NumericalError  # noqa: E402

__all__ = ["InputError", "NumericalError", "__version__"]
