"""Unit conversions and physical constants, as named constants.

Everything inside the package is SI (rad, rad/s, m/s^2, s, Hz); degrees appear only at the
public boundary, in arguments whose names carry the unit (``rate_dps``, ``error_deg``).

Constants
---------
DEG : float
    One degree in radians.
G0 : float
    Standard gravity, m/s^2 (CGPM 1901, ISO 80000-3). The paper writes "10 m/s^2 = 1 g" without
    saying which g it used; the acceleration path takes ``g_ms2`` as a parameter defaulting to G0.
PERCENT : float
    One percent as a fraction.
"""

import numpy as np

DEG = np.pi / 180.0
RAD = 180.0 / np.pi
G0 = 9.80665
PERCENT = 1e-2

__all__ = ["DEG", "RAD", "G0", "PERCENT"]
