"""Fiala tire model in Abe's formulation: brush theory with anisotropic stiffness and a friction circle.

Pure side slip gives Fiala's cubic, ``Fy = -Ca tan(a) + Ca^2 |tan a| tan a / (3 mu Fz) - Ca^3 tan^3 a /
(27 mu^2 Fz^2)`` up to ``|tan a| = 3 mu Fz / Ca``, then ``-mu Fz sgn(a)``; combined slip shares one friction
circle (see :mod:`vdyn.tires.brush`). References: E. Fiala, *Seitenkräfte am rollenden Luftreifen*, VDI-Z 96
(1954); M. Abe, *Vehicle Handling Dynamics*, 2nd ed., 2015, ch. 2.
"""

from vdyn.tires.brush import brush_output


def fiala(fz, kappa, alpha, cornering_stiffness, slip_stiffness, mu, half_length=0.1):
    """Forces [N] and aligning moment [N m] of the Fiala model (ISO-W).

    Parameters
    ----------
    fz : array_like
        Vertical load [N].
    kappa, alpha : array_like
        Longitudinal slip [-] and slip angle [rad].
    cornering_stiffness : float
        ``-dFy/dalpha`` at zero slip, positive [N/rad].
    slip_stiffness : float
        ``dFx/dkappa`` at zero slip, positive [N].
    mu : float
        Friction coefficient [-].
    half_length : float
        Contact half length [m]; sets the aligning moment (trail ``a/3`` at small slip).
    """
    return brush_output(fz, kappa, alpha, slip_stiffness, cornering_stiffness, mu, mu, half_length)
