"""Dugoff tire model with friction reduction by sliding speed.

``lambda = mu Fz (1 + kappa) / (2 sqrt((Ck kappa)^2 + (Ca tan a)^2))``, ``f = (2 - lambda) lambda`` for
``lambda < 1`` else 1; ``Fx = Ck kappa/(1 + kappa) f``, ``Fy = -Ca tan(a)/(1 + kappa) f`` (ISO-W, with
``kappa`` the MF longitudinal slip; Dugoff's brake slip is ``s = -kappa/(1 + kappa)``). Friction falls with the
sliding speed: ``mu = mu0 (1 - A_s V_x sqrt(kappa^2 + tan^2 a))``. Reference: H. Dugoff, P. S. Fancher,
L. Segel, *An analysis of tire traction properties and their influence on vehicle dynamic performance*, SAE
700377 (1970).
"""

import math

import numpy as np
from numba import njit

from vdyn.tires.base import trail_output


def dugoff(fz, kappa, alpha, cornering_stiffness, slip_stiffness, mu, friction_reduction=0.0, vx=20.0, trail=0.0):
    """Forces [N] and aligning moment [N m] of the Dugoff model (ISO-W).

    Parameters
    ----------
    fz : array_like
        Vertical load [N].
    kappa, alpha : array_like
        Longitudinal slip [-] and slip angle [rad].
    cornering_stiffness, slip_stiffness : float
        Positive slip stiffnesses [N/rad] and [N].
    mu : float
        Friction coefficient at zero sliding speed [-].
    friction_reduction : float
        ``A_s``, friction reduction per unit sliding speed [s/m].
    vx : array_like
        Forward speed [m/s] (for the sliding speed).
    trail : float
        Pneumatic trail giving ``Mz = -trail Fy`` [m].
    """
    fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
    kappa = np.asarray(kappa, dtype=float)
    tan_alpha = np.tan(alpha)
    sliding = np.abs(vx) * np.hypot(kappa, tan_alpha)
    mu_eff = np.maximum(mu * (1.0 - friction_reduction * sliding), 0.0)
    demand = np.hypot(slip_stiffness * kappa, cornering_stiffness * tan_alpha)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        lam = np.where(demand > 0, mu_eff * fz * np.abs(1.0 + kappa) / (2.0 * demand), np.inf)
        # below lambda = 1 the 1/(1 + kappa) of the slips cancels: finite for a locked wheel
        sliding = np.where(demand > 0, mu_eff * fz * (2.0 - lam) / (2.0 * demand), 0.0)
        fx = np.where(lam < 1.0, slip_stiffness * kappa * sliding, slip_stiffness * kappa / (1.0 + kappa))
        fy = np.where(
            lam < 1.0, -cornering_stiffness * tan_alpha * sliding, -cornering_stiffness * tan_alpha / (1.0 + kappa)
        )
    return trail_output(fx, fy, trail, cornering_stiffness, slip_stiffness, mu_eff)


@njit(cache=True, error_model="numpy")
def dugoff_point(fz, kappa, alpha, cornering_stiffness, slip_stiffness, mu, friction_reduction, vx, trail):
    """Compiled scalar twin of :func:`dugoff`: returns ``(fx, fy, mz)`` [N, N, N m]."""
    fz = max(fz, 0.0)
    tan_alpha = math.tan(alpha)
    mu_eff = max(mu * (1.0 - friction_reduction * abs(vx) * math.hypot(kappa, tan_alpha)), 0.0)
    demand = math.hypot(slip_stiffness * kappa, cornering_stiffness * tan_alpha)
    if demand == 0.0:
        return 0.0, 0.0, 0.0
    lam = mu_eff * fz * abs(1.0 + kappa) / (2.0 * demand)
    if lam < 1.0:
        sliding = mu_eff * fz * (2.0 - lam) / (2.0 * demand)
        fx, fy = slip_stiffness * kappa * sliding, -cornering_stiffness * tan_alpha * sliding
    else:
        fx, fy = slip_stiffness * kappa / (1.0 + kappa), -cornering_stiffness * tan_alpha / (1.0 + kappa)
    return fx, fy, -trail * fy
