"""Semi-physical analytical tire of Gim and Nikravesh (the "UA tire").

The tread is an elastic foundation; the contact splits into an adhesion region of normalised length
``l_n = 1 - psi`` and a sliding region (:mod:`vdyn.tires.brush`). Beyond the brush model it has direction
dependent friction (a friction ellipse of ``mu_x``, ``mu_y``) and the aligning moment of the longitudinal force
acting at the laterally deflected contact centre, ``-Fx Fy / k_y`` with the carcass lateral stiffness ``k_y``.
References: G. Gim, P. E. Nikravesh, *An analytical model of pneumatic tyres for vehicle dynamic simulations*,
Int. J. Vehicle Design 11 (1990) 589-618 and 12 (1991) 19-39, 217-228.
"""

import numpy as np

from vdyn.tires.brush import brush_output


def gim(fz, kappa, alpha, cornering_stiffness, slip_stiffness, mu_x, mu_y, half_length, lateral_stiffness=np.inf):
    """Forces [N] and aligning moment [N m] of the Gim (UA) tire (ISO-W).

    Parameters
    ----------
    fz : array_like
        Vertical load [N].
    kappa, alpha : array_like
        Longitudinal slip [-] and slip angle [rad].
    cornering_stiffness, slip_stiffness : float
        Positive slip stiffnesses [N/rad] and [N].
    mu_x, mu_y : float
        Friction coefficients along x and y [-].
    half_length : float
        Contact half length [m].
    lateral_stiffness : float
        Carcass lateral stiffness [N/m]; infinite (default) for a rigid carcass.
    """

    def offset_moment(fx, fy):
        return -fx * fy / lateral_stiffness

    return brush_output(fz, kappa, alpha, slip_stiffness, cornering_stiffness, mu_x, mu_y, half_length, offset_moment)
