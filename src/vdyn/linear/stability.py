"""Directional stability of the linear yaw-plane model: modal figures and the critical speed of combinations."""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from vdyn.linear.system import yaw_plane_model

#: Default speed range of the critical-speed search [m/s].
MIN_SEARCH_SPEED = 0.5
MAX_SEARCH_SPEED = 100.0
#: Default step of the scan that brackets the first crossing [m/s].
SEARCH_STEP = 0.1


@dataclass(frozen=True)
class CriticalSpeed:
    """Onset of instability: the lowest speed at which an eigenvalue enters the right half plane.

    Attributes
    ----------
    speed : float or None
        Critical speed [m/s]; None if stable over the whole search range; ``0.0`` if unstable already at the
        lowest speed searched.
    mode : str or None
        ``divergent`` (a real eigenvalue crosses zero: oversteer spin, jackknife, trailer swing) or
        ``oscillatory`` (a complex pair crosses: trailer sway, snaking).
    frequency : float or None
        Frequency of an oscillatory mode at onset [Hz].
    search_range : (float, float)
        Speeds searched [m/s].
    """

    speed: float | None
    mode: str | None
    frequency: float | None
    search_range: tuple


def modal_figures(a) -> tuple[float | None, float | None]:
    """Undamped natural frequency ``sqrt(det A)`` [rad/s] and damping ratio ``-tr A / (2 sqrt(det A))`` [-]
    of a 2-state system; both None when ``det A <= 0``."""
    determinant = float(np.linalg.det(a))
    if determinant <= 0.0:
        return None, None
    frequency = float(np.sqrt(determinant))
    return frequency, float(-np.trace(a) / (2.0 * frequency))


def critical_speed(vehicle, max_speed=MAX_SEARCH_SPEED, min_speed=MIN_SEARCH_SPEED, step=SEARCH_STEP):
    """Lowest forward speed at which the linear model becomes unstable, and the kind of the unstable mode.

    The largest real part of the eigenvalues is scanned from ``min_speed`` to ``max_speed`` [m/s] in steps of
    ``step`` [m/s]; the first sign change is refined with Brent's method. An instability confined to a band
    narrower than ``step`` can be missed.

    Parameters
    ----------
    vehicle : Vehicle or YawPlaneModel
        Single unit or combination.
    max_speed, min_speed, step : float
        Search range and scan step [m/s].

    Returns
    -------
    CriticalSpeed
    """
    model = yaw_plane_model(vehicle)

    def growth(speed):
        return model.eigenvalues(speed)[0].real

    speeds = np.linspace(min_speed, max_speed, int(np.ceil((max_speed - min_speed) / step)) + 1)
    unstable = np.flatnonzero([growth(speed) > 0.0 for speed in speeds])
    if not unstable.size:
        return CriticalSpeed(None, None, None, (min_speed, max_speed))
    k = unstable[0]
    onset = 0.0 if k == 0 else brentq(growth, speeds[k - 1], speeds[k], xtol=1e-12, rtol=1e-14)
    probe = max(onset, min_speed) * (1.0 + 1e-6) + 1e-9
    eigenvalue = model.eigenvalues(probe)[0]
    oscillatory = abs(eigenvalue.imag) > 1e-6 * max(1.0, abs(eigenvalue))
    return CriticalSpeed(
        speed=float(onset),
        mode="oscillatory" if oscillatory else "divergent",
        frequency=float(abs(eigenvalue.imag) / (2 * np.pi)) if oscillatory else None,
        search_range=(min_speed, max_speed),
    )
