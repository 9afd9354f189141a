r"""Time and frequency response of a :class:`~vdyn.linear.system.LinearSystem` to the steer input.

Step response to an ideal unit step at ``t = 0`` (the ISO 7401 time origin, 50 % of the input, is then 0):

.. math:: y(t) = D + C (e^{A t} - I) A^{-1} B, \qquad \dot y(t) = C e^{A t} B.

The metrics follow ISO 7401: response time to 90 % of the steady-state value, peak response time to the first
peak, overshoot ``(y_peak - y_ss) / y_ss`` as a fraction. They are found exactly: a dense grid brackets the
crossing, then Brent's method refines it on the closed form.
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.optimize import brentq

from vdyn.linear.system import LinearSystem

#: Settling horizon of the step metrics in time constants of the slowest mode.
HORIZON_TIME_CONSTANTS = 20.0
#: Overshoot below this fraction counts as no peak (numerical noise of an overdamped response).
MIN_OVERSHOOT = 1e-9


@dataclass(frozen=True)
class StepInfo:
    """ISO 7401 step-response metrics of one output (None where undefined, e.g. an unstable system).

    Attributes
    ----------
    steady_state : float or None
        Steady-state value per unit step [output unit per rad].
    response_time : float or None
        Time to reach 90 % of the steady-state value [s].
    peak_time : float or None
        Time of the first peak above the steady-state value [s]; None without overshoot.
    peak_value : float or None
        Output at the first peak [output unit per rad].
    overshoot : float or None
        ``(peak - steady_state) / steady_state`` [-]; 0 without a peak.
    """

    steady_state: float | None
    response_time: float | None
    peak_time: float | None
    peak_value: float | None
    overshoot: float | None


@dataclass(frozen=True)
class StepResponse:
    """Response of every output to a unit step of the steer input.

    Attributes
    ----------
    time : ndarray
        Time [s].
    outputs : dict of str to ndarray
        Output name to response per rad of steer input.
    """

    time: np.ndarray
    outputs: dict

    def to_pandas(self):
        """A DataFrame indexed by time [s], one column per output."""
        import pandas as pd

        return pd.DataFrame(self.outputs, index=pd.Index(self.time, name="time"))


@dataclass(frozen=True)
class FrequencyResponse:
    """Complex frequency response of every output to the steer input.

    Attributes
    ----------
    frequency : ndarray
        Frequency [Hz].
    outputs : dict of str to ndarray
        Output name to complex response (output unit per rad of steer input).
    """

    frequency: np.ndarray
    outputs: dict

    def gain(self, name) -> np.ndarray:
        """Magnitude of output ``name`` per rad of steer input."""
        return np.abs(self.outputs[name])

    def phase(self, name) -> np.ndarray:
        """Unwrapped phase of output ``name`` relative to the steer input [rad]."""
        return np.unwrap(np.angle(self.outputs[name]))

    def to_pandas(self):
        """A DataFrame indexed by frequency [Hz] with ``<output>_gain`` and ``<output>_phase`` [rad] columns."""
        import pandas as pd

        columns = {}
        for name in self.outputs:
            columns[f"{name}_gain"] = self.gain(name)
            columns[f"{name}_phase"] = self.phase(name)
        return pd.DataFrame(columns, index=pd.Index(self.frequency, name="frequency"))


def is_stable(system: LinearSystem) -> bool:
    """True if every eigenvalue of the system has a negative real part."""
    return bool(np.all(system.eigenvalues().real < 0.0))


def _grid(system: LinearSystem):
    """Time grid fine enough to bracket the first peak and the 90 % crossing of any output."""
    eigenvalues = system.eigenvalues()
    slowest = np.min(-eigenvalues.real)
    fastest = np.max(np.abs(eigenvalues))
    duration = HORIZON_TIME_CONSTANTS / slowest
    if np.any(eigenvalues.imag != 0):
        duration = max(duration, 2 * np.pi / np.min(np.abs(eigenvalues.imag[eigenvalues.imag != 0])))
    points = int(np.clip(50 * duration * max(fastest, 1e-9) / (2 * np.pi), 2000, 200_000))
    return np.linspace(0.0, duration, points)


class _StepEvaluator:
    """Step response ``y`` and its rate ``dy/dt`` of all outputs at any times (outputs x times)."""

    def __init__(self, system: LinearSystem):
        self.system = system
        a, self.b = system.A, system.B[:, 0]
        self.values, self.vectors = np.linalg.eig(a)
        self.x_ss = -np.linalg.solve(a, self.b)
        self.steady = system.D[:, 0] + system.C @ self.x_ss
        self.modal = np.linalg.cond(self.vectors) < 1e8  # else repeated eigenvalues: use expm
        if self.modal:
            inverse = np.linalg.inv(self.vectors)
            self.x_modal, self.b_modal = inverse @ self.x_ss, inverse @ self.b

    def __call__(self, time):
        time = np.atleast_1d(np.asarray(time, dtype=float))
        if self.modal:
            modes = np.exp(np.outer(self.values, time))  # modes x time
            transition_x = (self.vectors @ (modes * self.x_modal[:, None])).real
            transition_b = (self.vectors @ (modes * self.b_modal[:, None])).real
        else:
            transitions = scipy.linalg.expm(self.system.A[None] * time[:, None, None])
            transition_x = (transitions @ self.x_ss).T
            transition_b = (transitions @ self.b).T
        y = self.steady[:, None] - self.system.C @ transition_x
        return y, self.system.C @ transition_b


def step_response(system: LinearSystem, time=None) -> StepResponse:
    """Response of every output of a stable system to a unit step of the steer input at t = 0.

    Parameters
    ----------
    system : LinearSystem
        The system.
    time : array of float, optional
        Times [s]; by default a grid until the response has settled.
    """
    time = _grid(system) if time is None else np.asarray(time, dtype=float)
    y, _ = _StepEvaluator(system)(time)
    return StepResponse(time, dict(zip(system.outputs, y, strict=True)))


def step_info(system: LinearSystem, output: str = "yaw_rate") -> StepInfo:
    """ISO 7401 metrics of the response of ``output`` to an ideal unit step of the steer input.

    Parameters
    ----------
    system : LinearSystem
        The system.
    output : str
        Output name (``yaw_rate``, ``lateral_acceleration``, ``sideslip``, ...).

    Returns
    -------
    StepInfo
        All None for an unstable system; response and peak times in [s].
    """
    if not is_stable(system):
        return StepInfo(None, None, None, None, None)
    index = system.outputs.index(output)
    evaluate = _StepEvaluator(system)
    steady = evaluate.steady[index]
    if steady == 0.0:
        return StepInfo(0.0, None, None, None, None)

    def value(t):
        return evaluate(t)[0][index, 0]

    def rate(t):
        return evaluate(t)[1][index, 0]

    time = _grid(system)
    y, dy = evaluate(time)
    sign = np.sign(steady)
    reached = np.flatnonzero(sign * (y[index] - 0.9 * steady) >= 0.0)
    response_time = None
    if reached.size:
        k = reached[0]
        response_time = 0.0 if k == 0 else brentq(lambda t: value(t) - 0.9 * steady, time[k - 1], time[k], xtol=1e-12)
    turns = np.flatnonzero((sign * dy[index][:-1] > 0.0) & (sign * dy[index][1:] <= 0.0))
    if turns.size:
        k = turns[0]
        peak_time = brentq(rate, time[k], time[k + 1], xtol=1e-12)
        peak = value(peak_time)
        overshoot = (peak - steady) / steady
        if overshoot > MIN_OVERSHOOT:
            return StepInfo(steady, response_time, peak_time, peak, overshoot)
    return StepInfo(steady, response_time, None, None, 0.0)


def frequency_response(system: LinearSystem, frequency) -> FrequencyResponse:
    """Frequency response ``C (j w I - A)^-1 B + D`` of every output to the steer input.

    Parameters
    ----------
    system : LinearSystem
        The system.
    frequency : array of float
        Frequencies [Hz].
    """
    frequency = np.asarray(frequency, dtype=float)
    n = system.A.shape[0]
    s = 2j * np.pi * frequency
    resolvent = np.linalg.solve(s[:, None, None] * np.eye(n) - system.A, np.broadcast_to(system.B, (len(s), n, 1)))
    response = (system.C @ resolvent)[..., 0].T + system.D
    return FrequencyResponse(frequency, dict(zip(system.outputs, response, strict=True)))
