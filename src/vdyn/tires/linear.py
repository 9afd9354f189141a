"""Linear tire: forces proportional to slip, optionally saturating on the friction circle ``mu Fz``."""

import math

import numpy as np
from numba import njit

from vdyn.tires.base import trail_output


def linear(fz, kappa, alpha, cornering_stiffness, slip_stiffness, mu=None, trail=0.0):
    """``Fx = Ck kappa``, ``Fy = -Ca alpha`` (ISO-W), ``Mz = -trail Fy``; with ``mu`` the resultant is limited
    to ``mu Fz`` keeping its direction.

    Parameters
    ----------
    fz : array_like
        Vertical load [N] (only for the saturation).
    kappa, alpha : array_like
        Longitudinal slip [-] and slip angle [rad].
    cornering_stiffness, slip_stiffness : float
        Positive slip stiffnesses [N/rad] and [N].
    mu : float, optional
        Friction coefficient for saturation [-]; None for an unbounded linear tire.
    trail : float
        Pneumatic trail [m].
    """
    fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
    fx = slip_stiffness * np.asarray(kappa, dtype=float)
    fy = -cornering_stiffness * np.asarray(alpha, dtype=float)
    fx, fy = np.broadcast_arrays(fx, fy)
    if mu is not None:
        demand = np.hypot(fx, fy)
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.where(demand > mu * fz, mu * fz / demand, 1.0)
        fx, fy = fx * scale, fy * scale
    shape = np.broadcast_shapes(np.shape(fx), np.shape(fz))
    fx, fy = np.broadcast_to(fx, shape), np.broadcast_to(fy, shape)
    return trail_output(fx, fy, trail, cornering_stiffness, slip_stiffness, mu)


@njit(cache=True, error_model="numpy")
def linear_point(fz, kappa, alpha, cornering_stiffness, slip_stiffness, mu, trail):
    """Compiled scalar twin of :func:`linear` (``mu`` <= 0: no saturation): returns ``(fx, fy, mz)``."""
    fx, fy = slip_stiffness * kappa, -cornering_stiffness * alpha
    demand = math.hypot(fx, fy)
    limit = mu * max(fz, 0.0)
    if mu > 0.0 and demand > limit:
        fx, fy = fx * limit / demand, fy * limit / demand
    return fx, fy, -trail * fy
