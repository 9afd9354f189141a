r"""Transient slip: first-order relaxation of slip angle and longitudinal slip.

The slip the tire force responds to lags the kinematic slip ``s`` with the relaxation length ``sigma``:

.. math:: \frac{\sigma}{|V_x|} \frac{d s'}{dt} + s' = s,

a time constant ``tau = sigma / |V_x|`` (Pacejka 2012, sec. 7.2; for MF files ``sigma`` is the file's
relaxation length, :attr:`TireOutput.relaxation_length_y`). :func:`relaxation_step` advances it exactly for
a slip that varies linearly over the step (first-order hold), so it is stable for any step and speed,
standstill included (``tau -> inf`` freezes the lagged slip). It is compiled for the simulation core;
:func:`relax` applies it to sampled series.
"""

import math

import numpy as np
from numba import njit


@njit(cache=True)
def relaxation_step(lagged, slip_start, slip_end, speed, length, dt):
    """Lagged slip after a step of ``dt`` [s] with the kinematic slip going linearly from ``slip_start`` to
    ``slip_end`` (same unit as ``lagged``), at forward speed ``speed`` [m/s] and relaxation length ``length``
    [m] (> 0)."""
    rate = abs(speed) / length  # 1/tau [1/s]
    if rate * dt < 1e-12:
        return lagged
    decay = math.exp(-rate * dt)
    slope = (slip_end - slip_start) / dt
    tau = 1.0 / rate
    return slip_end - slope * tau + (lagged - slip_start + slope * tau) * decay


@njit(cache=True)
def _relax_series(time, slip, speed, length, initial):
    lagged = np.empty_like(slip)
    lagged[0] = initial
    for k in range(1, slip.shape[0]):
        mean_speed = 0.5 * (speed[k - 1] + speed[k])
        lagged[k] = relaxation_step(lagged[k - 1], slip[k - 1], slip[k], mean_speed, length, time[k] - time[k - 1])
    return lagged


def relax(time, slip, speed, length, initial=0.0):
    """Lagged slip of a sampled kinematic slip series.

    Parameters
    ----------
    time : array_like
        Increasing times [s].
    slip : array_like
        Kinematic slip angle [rad] or longitudinal slip [-] at those times.
    speed : float or array_like
        Forward speed [m/s].
    length : float
        Relaxation length [m], > 0.
    initial : float
        Lagged slip at the first time.
    """
    time = np.asarray(time, dtype=float)
    slip = np.asarray(slip, dtype=float)
    speed = np.broadcast_to(np.asarray(speed, dtype=float), time.shape).copy()
    return _relax_series(time, slip, speed, float(length), float(initial))
