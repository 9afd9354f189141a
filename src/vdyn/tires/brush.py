r"""Brush theory: the tread as an elastic foundation of bristles over a parabolic pressure distribution.

Theoretical slips (Pacejka 2012, eq. 3.x): ``sigma_x = kappa/(1 + kappa)``, ``sigma_y = tan(alpha)/(1 + kappa)``.
With the slip stiffnesses ``C_k`` [N] and ``C_a`` [N/rad], the adhesion-to-sliding measure is

.. math:: \psi = \frac{\sqrt{(C_k \sigma_x)^2 + (C_a \sigma_y)^2}}{3 \mu F_z},

the resultant force ``F = mu Fz (1 - (1 - psi)^3)`` for ``psi < 1`` and ``mu Fz`` beyond (full sliding), acting
along the stiffness-weighted slip direction; the aligning moment of the adhesion region is
``mu Fz a psi (1 - psi)^3`` (pneumatic trail ``a/3`` at small slip). ISO-W signs: ``Fy`` opposes ``alpha``.
References: H. B. Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., 2012, sec. 3.2 (brush model, parabolic
pressure, combined slip); M. Abe, *Vehicle Handling Dynamics*, 2nd ed., 2015, ch. 2 (Fiala form, friction circle).
"""

import math

import numpy as np
from numba import njit

from vdyn.tires.base import TireOutput


def brush_forces(fz, kappa, alpha, slip_stiffness, cornering_stiffness, mu_x, mu_y, half_length):
    """Combined-slip forces and aligning moment of the brush model.

    Parameters
    ----------
    fz : array_like
        Vertical load [N].
    kappa, alpha : array_like
        Longitudinal slip [-] and slip angle [rad], ISO-W.
    slip_stiffness, cornering_stiffness : float or array_like
        ``C_k = dFx/dkappa`` [N] and ``C_a = -dFy/dalpha`` [N/rad] at zero slip, positive.
    mu_x, mu_y : float or array_like
        Friction coefficients along x and y [-]; unequal values give a friction ellipse.
    half_length : float or array_like
        Contact half length ``a`` [m] (sets the aligning moment).

    Returns
    -------
    fx, fy, mz, trail : ndarray
        Forces [N], aligning moment [N m], pneumatic trail [m].
    """
    fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
    kappa = np.asarray(kappa, dtype=float)
    # stiffness-weighted slip without the 1/(1 + kappa) factor: finite for a locked wheel (kappa = -1)
    demand_x, demand_y = slip_stiffness * kappa, cornering_stiffness * np.tan(alpha)
    demand = np.hypot(demand_x, demand_y)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        direction_x = np.where(demand > 0, demand_x / demand, 0.0)
        direction_y = np.where(demand > 0, demand_y / demand, 0.0)
        mu = np.where(
            demand > 0, 1.0 / np.hypot(direction_x / mu_x, direction_y / mu_y), np.minimum(mu_x, mu_y) + 0 * demand
        )
        psi = np.where(fz > 0, demand / (3.0 * mu * fz * np.abs(1.0 + kappa)), np.inf)
    adhesion = np.clip(1.0 - psi, 0.0, 1.0)
    force = mu * fz * (1.0 - adhesion**3)
    moment = mu * fz * half_length * np.minimum(psi, 1.0) * adhesion**3
    with np.errstate(divide="ignore", invalid="ignore"):
        trail = np.where(force > 0, moment / force, half_length / 3.0)
    return force * direction_x, -force * direction_y, moment * direction_y, trail


def brush_output(fz, kappa, alpha, slip_stiffness, cornering_stiffness, mu_x, mu_y, half_length, extra_mz=0.0):
    """A :class:`TireOutput` of :func:`brush_forces` (``extra_mz`` [N m] is added to the aligning moment)."""
    fx, fy, mz, trail = brush_forces(fz, kappa, alpha, slip_stiffness, cornering_stiffness, mu_x, mu_y, half_length)
    shape = np.shape(fx)
    zeros = np.zeros(shape)
    return TireOutput(
        fx=fx,
        fy=fy,
        mz=mz + extra_mz(fx, fy) if callable(extra_mz) else mz + extra_mz,
        mx=zeros,
        my=zeros,
        trail=trail,
        contact_half_length=np.broadcast_to(half_length, shape).astype(float),
        slip_stiffness=np.broadcast_to(slip_stiffness, shape).astype(float),
        cornering_stiffness=-np.broadcast_to(cornering_stiffness, shape).astype(float),
        mu_x=np.broadcast_to(mu_x, shape).astype(float),
        mu_y=np.broadcast_to(mu_y, shape).astype(float),
    )


def brush(fz, kappa, alpha, tread_stiffness, half_length, mu):
    """Isotropic brush model (Pacejka 2012, sec. 3.2.3) with parabolic pressure and combined slip.

    Parameters
    ----------
    fz : array_like
        Vertical load [N].
    kappa, alpha : array_like
        Longitudinal slip [-] and slip angle [rad], ISO-W.
    tread_stiffness : float
        Bristle stiffness per unit length of the contact ``c_p`` [N/m^2]; both slip stiffnesses are
        ``2 c_p a^2``.
    half_length : float
        Contact half length ``a`` [m].
    mu : float
        Friction coefficient [-].
    """
    stiffness = 2.0 * tread_stiffness * half_length**2
    return brush_output(fz, kappa, alpha, stiffness, stiffness, mu, mu, half_length)


@njit(cache=True, error_model="numpy")
def brush_point(fz, kappa, alpha, slip_stiffness, cornering_stiffness, mu_x, mu_y, half_length, lateral_stiffness):
    """Compiled scalar twin of :func:`brush_forces` plus Gim's offset moment ``-Fx Fy / k_y``:
    returns ``(fx, fy, mz)`` [N, N, N m] (``lateral_stiffness`` infinite for none)."""
    fz = max(fz, 0.0)
    demand_x, demand_y = slip_stiffness * kappa, cornering_stiffness * math.tan(alpha)
    demand = math.hypot(demand_x, demand_y)
    if demand == 0.0 or fz == 0.0:
        return 0.0, 0.0, 0.0
    direction_x, direction_y = demand_x / demand, demand_y / demand
    mu = 1.0 / math.hypot(direction_x / mu_x, direction_y / mu_y)
    psi = demand / (3.0 * mu * fz * abs(1.0 + kappa))
    adhesion = min(max(1.0 - psi, 0.0), 1.0)
    force = mu * fz * (1.0 - adhesion**3)
    fx, fy = force * direction_x, -force * direction_y
    mz = mu * fz * half_length * min(psi, 1.0) * adhesion**3 * direction_y - fx * fy / lateral_stiffness
    return fx, fy, mz
