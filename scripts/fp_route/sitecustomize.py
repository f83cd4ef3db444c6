"""A second numerical code path for the reproduction check: another machine's rounding, here.

Python imports this module at start-up when scripts/fp_route is on PYTHONPATH (the notebook
runner puts it there when GYRO_ATTITUDE_FP_ROUTE is set). It does nothing otherwise.

GYRO_ATTITUDE_FP_ROUTE=libm
    Another libm: numpy's float64 transcendental functions (sin, cos, arctan2, exp, log, ...)
    return a result one unit in the last place (ulp) away from this machine's for about half
    of the elements, chosen by a bit of the result itself (deterministic). Machines differ
    exactly so: an AVX-512 CPU takes numpy's SIMD (SVML) exp/log/sin/cos, an AVX2 CPU glibc's,
    and the two disagree by up to a few ulp. Plotting runs the same perturbed numpy.
GYRO_ATTITUDE_FP_ROUTE=downward | upward
    Directed rounding: the FPU rounds every operation towards -inf (+inf), so that every
    rounding error of the computation has the same sign, the worst case of error accumulation.
    Figure drawing (matplotlib's Figure.draw) runs with round-to-nearest, since a rasteriser
    is the same compiled code on every machine. A stress test, harsher than any real machine.
"""

import os

_ROUTE = os.environ.get("GYRO_ATTITUDE_FP_ROUTE", "")
_FE = {"downward": 0x400, "upward": 0x800, "nearest": 0x000}   # x86-64 <fenv.h>

if _ROUTE == "libm":
    import numpy as _np

    _NAMES = ("sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "sinh", "cosh",
              "tanh", "exp", "exp2", "expm1", "log", "log2", "log10", "log1p", "power", "hypot")

    def _nudge(out):
        """Results one ulp up where bit 1 of their mantissa is set: deterministic, ~half."""
        for r in (out if isinstance(out, tuple) else (out,)):
            if isinstance(r, _np.ndarray) and r.dtype == _np.float64 and r.size:
                flip = (r.view(_np.uint64) & 2).astype(bool) & _np.isfinite(r)
                r[flip] = _np.nextafter(r[flip], _np.inf)
        if isinstance(out, _np.float64) and _np.isfinite(out) and \
                int(_np.asarray(out).view(_np.uint64)) & 2:
            out = _np.float64(_np.nextafter(out, _np.inf))
        return out

    class _Perturbed:
        """A numpy ufunc whose results (its methods' too: outer, reduce, ...) are nudged."""

        def __init__(self, ufunc):
            self.ufunc = ufunc
            self.__name__ = ufunc.__name__
            self.__doc__ = ufunc.__doc__

        def __call__(self, *args, **kwargs):
            return _nudge(self.ufunc(*args, **kwargs))

        def __getattr__(self, name):
            attr = getattr(self.ufunc, name)
            if callable(attr):
                return lambda *a, **k: _nudge(attr(*a, **k))
            return attr

    for _name in _NAMES:
        setattr(_np, _name, _Perturbed(getattr(_np, _name)))
elif _ROUTE in ("downward", "upward"):
    import ctypes
    import ctypes.util

    _libm = ctypes.CDLL(ctypes.util.find_library("m"))
    if _libm.fesetround(_FE[_ROUTE]) != 0:
        raise RuntimeError(f"GYRO_ATTITUDE_FP_ROUTE={_ROUTE}: fesetround failed")

    import matplotlib.figure  # eagerly, to patch its draw: only on this stress route

    _draw = matplotlib.figure.Figure.draw

    def _nearest_draw(self, renderer):
        _libm.fesetround(_FE["nearest"])
        try:
            return _draw(self, renderer)
        finally:
            _libm.fesetround(_FE[_ROUTE])
    matplotlib.figure.Figure.draw = _nearest_draw
elif _ROUTE:
    raise RuntimeError(f"GYRO_ATTITUDE_FP_ROUTE: {_ROUTE!r} is not one of 'libm', 'downward', "
                       "'upward'")
