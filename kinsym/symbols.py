"""The paper's symbols, shared by every derivation (sympy only).

Names follow the paper: phi1, phi2 (wheel angles), rho = b/a (eq. 3b),
a1..a4 (link lengths), beta (eq. 6), sigma1, sigma2 (Freudenstein angles,
eq. 7), x, y (eq. 8), and the data-set moments M_AA .. M_DD.
"""

from __future__ import annotations

import sympy as sp

__all__ = [
    "phi1", "phi2", "rho", "a", "b", "theta_i", "theta_e",
    "a1", "a2", "a3", "a4", "beta", "sigma1", "sigma2", "k1", "k2", "k3",
    "x", "y", "DATA_NAMES", "MOMENT_NAMES", "moment_symbols",
    "wheelbase", "kingpin_track", "max_inner",
]

phi1, phi2 = sp.symbols("phi1 phi2", real=True)
rho = sp.Symbol("rho", positive=True)
a, b = sp.symbols("a b", positive=True)  # wheelbase, kingpin track (Fig. 1)
theta_i, theta_e = sp.symbols("vartheta_i vartheta_e", real=True)
a1, a2, a3, a4 = sp.symbols("a1 a2 a3 a4", real=True)
beta = sp.Symbol("beta", real=True)
sigma1, sigma2 = sp.symbols("sigma1 sigma2", real=True)
k1, k2, k3 = sp.symbols("k1 k2 k3", real=True)
x, y = sp.symbols("x y", real=True)

# Vehicle quantities (Fig. 1), distinct from the link lengths: the wheelbase
# l_w, the kingpin track b_k (rho = b_k / l_w, eq. 3b) and the maximum
# inner-wheel angle delta (rad).
wheelbase = sp.Symbol("l_w", positive=True)
kingpin_track = sp.Symbol("b_k", positive=True)
max_inner = sp.Symbol("delta", positive=True)

# The four data functions of eq. (9b), in this order.
DATA_NAMES = ("A", "B", "C", "D")
# Moments M_JK = sum_i J_i K_i (J <= K): the only way the data enter z.
MOMENT_NAMES = tuple(
    f"M_{j}{k}" for i, j in enumerate(DATA_NAMES) for k in DATA_NAMES[i:]
)


def moment_symbols() -> tuple[sp.Symbol, ...]:
    """M_AA, M_AB, M_AC, M_AD, M_BB, M_BC, M_BD, M_CC, M_CD, M_DD."""
    return tuple(sp.Symbol(n, real=True) for n in MOMENT_NAMES)
