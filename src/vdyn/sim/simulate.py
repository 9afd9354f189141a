"""``vdyn.simulate``: run a vehicle model under a steer input and return a :class:`~vdyn.sim.result.Result`."""

import math
import warnings
from dataclasses import dataclass

import numpy as np

from vdyn import __version__
from vdyn.errors import ModelError, SimulationError, VdynError
from vdyn.models import single_track
from vdyn.params import load_vehicle
from vdyn.params.schema import Vehicle
from vdyn.params.static import axle_groups, static_loads
from vdyn.sim.result import Event, Result
from vdyn.tires.compiled import VECTOR_LENGTH, compiled_tire

MODELS = ("single_track",)
CHANNEL_UNITS = {"x": "m", "y": "m", "yaw": "rad", "vx": "m/s", "vy": "m/s", "yaw_rate": "rad/s",
                 "lateral_acceleration": "m/s^2", "longitudinal_acceleration": "m/s^2", "sideslip": "rad",
                 "steer": "rad"}  # fmt: skip
#: Gain of the built-in speed holder [1/s].
SPEED_GAIN = 5.0
#: Side slip beyond which a run stops with a spin-out event [rad].
SPIN_OUT_SIDESLIP = math.radians(45.0)


def _steer_samples(steer, dt, steps):
    """Steer input [rad] at ``t_k`` and ``t_k + dt/2``: from a callable of time or a ``(times, values)`` pair."""
    times = np.arange(2 * steps + 1) * (dt / 2.0)
    if callable(steer):
        try:
            values = np.asarray(steer(times), dtype=float)
            if values.shape != times.shape:
                raise TypeError
        except (TypeError, ValueError):
            values = np.array([float(steer(t)) for t in times])
    elif steer is None:
        values = np.zeros_like(times)
    else:
        try:
            sample_times, sample_values = (np.asarray(part, dtype=float) for part in steer)
        except (TypeError, ValueError):
            raise SimulationError("steer: give a callable of time [s] or a (times, values) pair [s, rad]") from None
        if sample_times.ndim != 1 or sample_times.shape != sample_values.shape or np.any(np.diff(sample_times) <= 0):
            raise SimulationError("steer: times must be increasing and match the values in length")
        values = np.interp(times, sample_times, sample_values)
    if not np.all(np.isfinite(values)):
        raise SimulationError("steer: the input has non-finite values")
    return values


def _transfer_coefficients(unit):
    """Per axle, the load change per unit pitch moment ``m a_x h`` [1/m] by the lever rule over two groups."""
    groups = axle_groups(unit)
    coefficients = np.zeros(len(unit.axles))
    if len(groups) != 2:
        return coefficients, False
    front, rear = ([unit.axles[i].x for i in group] for group in groups)
    span = np.mean(front) - np.mean(rear)
    for sign, group in zip((-1.0, 1.0), groups, strict=True):
        for i in group:
            coefficients[i] = sign / (span * len(group))
    return coefficients, True


def _axle_table(vehicle: Vehicle):
    """Arrays of the single-track kernel: axle rows and the left/right MF parameter vectors."""
    unit = vehicle.units[0]
    loads = static_loads(vehicle)
    transfer, determinate = _transfer_coefficients(unit)
    rows, left, right = [], [], []
    for i, axle in enumerate(unit.axles):
        load = axle.static_load or loads.axles[0][i]
        if load is None:
            raise ModelError(f"units[0].axles[{i}]: static load indeterminate; give static_load [N]")
        if axle.tire is not None:
            (kind, left_vector), (_, right_vector) = compiled_tire(axle.tire, "LEFT"), compiled_tire(axle.tire, "RIGHT")
            stiffness = 0.0
        else:
            kind, stiffness = single_track.AXLE_STIFFNESS, axle.cornering_stiffness
            left_vector = right_vector = np.zeros(VECTOR_LENGTH)
        vectors = (left_vector, right_vector)
        rows.append([axle.x, axle.steer, axle.tire_count, load, transfer[i], kind, stiffness])
        left.append(vectors[0])
        right.append(vectors[1])
    return np.array(rows), np.array(left), np.array(right), determinate


METHODS = ("rk4", "reference")
#: Tolerances of the adaptive reference integration.
REFERENCE_TOLERANCES = {"rtol": 1e-10, "atol": 1e-12}


def _steer_at(steer):
    """The steer input [rad] as a function of one time [s] (for the adaptive reference)."""
    if callable(steer):
        return lambda t: float(steer(t))
    if steer is None:
        return lambda t: 0.0
    sample_times, sample_values = (np.asarray(part, dtype=float) for part in steer)
    return lambda t: float(np.interp(t, sample_times, sample_values))


def _reference_integration(state0, steer, steer_values, dt, steps, params, axles, left, right):
    """The same equations by scipy's adaptive DOP853 at tight tolerances, sampled at the fixed-step times."""
    from scipy.integrate import solve_ivp

    times = np.arange(steps + 1) * dt
    steer_at = _steer_at(steer)
    scratch = np.empty((4, len(axles)))
    last_ax = [0.0]  # coasting: a_x of the latest evaluation

    def rhs(t, state):
        rate, last_ax[0], _ = single_track.derivatives(
            state, steer_at(t), last_ax[0], params, axles, left, right, scratch
        )
        return rate

    solution = solve_ivp(rhs, (0.0, times[-1]), state0, method="DOP853", t_eval=times, **REFERENCE_TOLERANCES)
    states = solution.y.T
    done = states.shape[0]
    accelerations = np.zeros((done, 2))
    channels = np.zeros((done, 4, len(axles)))
    for k in range(done):
        _, accelerations[k, 0], accelerations[k, 1] = single_track.derivatives(
            states[k], steer_values[2 * k], 0.0, params, axles, left, right, channels[k]
        )
    return states, accelerations, channels, done


def simulate(
    vehicle,
    model="single_track",
    speed=20.0,
    steer=None,
    duration=5.0,
    dt=1e-3,
    hold_speed=True,
    method="rk4",
    controller=None,
    control_rate=100.0,
):
    """Simulate a vehicle under a steer input.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle, or a vehicle file / bundled name.
    model : str
        ``single_track`` (single units; more models follow).
    speed : float
        Initial (and, with ``hold_speed``, constant) forward speed [m/s], > 0.
    steer : callable or (times, values), optional
        Steer input [rad] (road-wheel angle of an axle with steer gain 1) as a function of time [s], or sampled
        values interpolated linearly; default straight ahead.
    duration : float
        Simulated time [s].
    dt : float
        Fixed integration step [s].
    hold_speed : bool
        Keep the forward speed with the built-in speed holder; False coasts.
    method : str
        ``rk4`` (fixed step, compiled) or ``reference`` (scipy's adaptive DOP853 at rtol 1e-10 on the same
        equations, sampled every ``dt``; slow, for verification; no events).
    controller : callable, optional
        ``controller(signals) -> commands`` called every ``1/control_rate`` seconds with the measured signals (a
        dict of ``time`` and the state channels, SI) and returning a dict with ``steer`` [rad]: a steer command
        added to ``steer`` and held until the next call. Plain Python (drivers, ESC, 4WS prototypes).
    control_rate : float
        Calls per second of ``controller`` [Hz]; the control period is rounded to whole steps.

    Returns
    -------
    Result
        Channels ``x, y, yaw, vx, vy, yaw_rate, lateral_acceleration, longitudinal_acceleration, sideslip,
        steer`` and per axle ``fz_<i>, fy_<i>, mz_<i>, slip_angle_<i>`` (i from 1, front to rear as in the file),
        SI units; events ``divergence``, ``spin_out`` (terminal) and ``wheel_lift_off``.
    """
    setup = _setup(vehicle, model, speed, steer, duration, dt, hold_speed, method)
    states = np.zeros((setup.steps + 1, single_track.N_STATES))
    accelerations = np.zeros((setup.steps + 1, 2))
    axle_channels = np.zeros((setup.steps + 1, 4, len(setup.axles)))
    if controller is not None:
        if method != "rk4":
            raise SimulationError("a controller runs with method='rk4'")
        report = _closed_loop(setup, controller, control_rate, states, accelerations, axle_channels)
    elif method == "reference":
        states, accelerations, axle_channels, done = _reference_integration(
            setup.state0, steer, setup.steer, dt, setup.steps, setup.params, setup.axles, setup.left, setup.right
        )
        report = (done, 0, -1, -1)
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            report = single_track.integrate(
                setup.state0, setup.steer, dt, setup.params, setup.axles, setup.left, setup.right, SPIN_OUT_SIDESLIP,
                states, accelerations, axle_channels,
            )  # fmt: skip
    return _result(setup, report, states, accelerations, axle_channels)


SIGNALS = ("x", "y", "yaw", "vx", "vy", "yaw_rate")


def _closed_loop(setup, controller, control_rate, states, accelerations, axle_channels):
    """Integrate in chunks of one control period, calling the Python controller between them."""
    if not control_rate > 0:
        raise SimulationError(f"control_rate = {control_rate}: must be > 0 Hz")
    period = max(1, int(round(1.0 / (control_rate * setup.dt))))
    open_loop = setup.steer.copy()
    state, ax, start, lift_off = setup.state0.copy(), 0.0, 0, -1
    while True:
        signals = {"time": start * setup.dt, **dict(zip(SIGNALS, state.tolist(), strict=True))}
        if start > 0:
            signals |= {"lateral_acceleration": float(accelerations[start, 1])}
        try:
            command = float(controller(signals).get("steer", 0.0))
        except Exception as exc:  # a user's controller: report it as a clear error
            raise SimulationError(f"controller failed at t = {signals['time']:.3f} s: {exc}") from exc
        stop = min(start + period, setup.steps)
        setup.steer[2 * start : 2 * stop + 1] = open_loop[2 * start : 2 * stop + 1] + command
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            done, code, at, lift = single_track.integrate(
                state, setup.steer[2 * start : 2 * stop + 1], setup.dt, setup.params, setup.axles, setup.left,
                setup.right, SPIN_OUT_SIDESLIP, states[start : stop + 1], accelerations[start : stop + 1],
                axle_channels[start : stop + 1], ax,
            )  # fmt: skip
        if lift >= 0 and lift_off < 0:
            lift_off = start + lift
        if code or stop == setup.steps:
            return start + done, code, (start + at if code else -1), lift_off
        state, ax, start = states[stop].copy(), float(accelerations[stop - 1, 0]), stop


@dataclass
class _Setup:
    """Everything a run needs, checked: the vehicle, the kernel's arrays and the metadata."""

    vehicle: Vehicle
    steps: int
    dt: float
    steer: np.ndarray
    state0: np.ndarray
    params: np.ndarray
    axles: np.ndarray
    left: np.ndarray
    right: np.ndarray
    metadata: dict


def _setup(vehicle, model, speed, steer, duration, dt, hold_speed, method) -> _Setup:
    if not isinstance(vehicle, Vehicle):
        vehicle = load_vehicle(vehicle)
    if model not in MODELS:
        raise SimulationError(f"model {model!r} is not available; models: {', '.join(MODELS)}")
    if vehicle.is_combination:
        raise SimulationError(f"{vehicle.name}: the single_track model is for single units; combinations follow")
    if method not in METHODS:
        raise SimulationError(f"method {method!r}: use one of {', '.join(METHODS)}")
    if not speed > 0 or not duration > 0 or not dt > 0:
        raise SimulationError(f"speed = {speed}, duration = {duration}, dt = {dt}: all must be > 0")
    steps = int(round(duration / dt))
    axles, left, right, determinate = _axle_table(vehicle)
    unit = vehicle.units[0]
    metadata = {
        "vehicle": vehicle.name,
        "model": model,
        "tires": [axle.tire.model if axle.tire else "axle cornering stiffness" for axle in unit.axles],
        "speed": speed,
        "duration": duration,
        "dt": dt,
        "method": method,
        "hold_speed": hold_speed,
        "load_transfer": bool(determinate and unit.cg_height),
        "vdyn_version": __version__,
    }
    return _Setup(
        vehicle=vehicle,
        steps=steps,
        dt=dt,
        steer=_steer_samples(steer, dt, steps),
        state0=np.array([0.0, 0.0, 0.0, speed, 0.0, 0.0]),
        params=np.array([unit.mass, unit.yaw_inertia, unit.cg_height or 0.0, float(hold_speed), speed, SPEED_GAIN]),
        axles=axles,
        left=left,
        right=right,
        metadata=metadata,
    )


def _result(setup: _Setup, report, states, accelerations, axle_channels) -> Result:
    done, code, event_step, lift_off = (int(value) for value in report)
    dt = setup.dt
    time = np.arange(done) * dt
    states, accelerations = states[:done], accelerations[:done]
    channels = {
        "x": states[:, 0],
        "y": states[:, 1],
        "yaw": states[:, 2],
        "vx": states[:, 3],
        "vy": states[:, 4],
        "yaw_rate": states[:, 5],
        "lateral_acceleration": accelerations[:, 1],
        "longitudinal_acceleration": accelerations[:, 0],
        "sideslip": np.arctan2(states[:, 4], np.abs(states[:, 3])),
        "steer": setup.steer[: 2 * done : 2],
    }
    units = dict(CHANNEL_UNITS)
    n_axles = len(setup.vehicle.units[0].axles)
    for i in range(n_axles):
        for row, (name, unit_name) in enumerate((("fz", "N"), ("fy", "N"), ("mz", "N m"), ("slip_angle", "rad"))):
            channels[f"{name}_{i + 1}"] = axle_channels[:done, row, i]
            units[f"{name}_{i + 1}"] = unit_name
    events = []
    if lift_off >= 0:
        events.append(Event("wheel_lift_off", lift_off * dt, False, "an axle load reached zero"))
    if code == single_track.DIVERGENCE:
        events.append(Event("divergence", event_step * dt, True, "non-finite state; the run stopped"))
    elif code == single_track.SPIN_OUT:
        events.append(
            Event("spin_out", event_step * dt, True, f"side slip beyond {math.degrees(SPIN_OUT_SIDESLIP):.0f} deg")
        )
    return Result(time, channels, units, dict(setup.metadata), events)


def simulate_batch(vehicles, speed=20.0, steer=None, duration=5.0, dt=1e-3, hold_speed=True, model="single_track"):
    """Simulate many variants at once, spread over all cores; each result equals its single :func:`simulate` run.

    Parameters
    ----------
    vehicles : sequence of (Vehicle or str)
        The variants (single units; their axle counts may differ).
    speed : float or sequence of float
        Speed of all variants or of each [m/s].
    steer : input or sequence of inputs, optional
        One steer input for all (a callable or a ``(times, values)`` pair) or a list with one per variant.
    duration, dt, hold_speed, model
        As for :func:`simulate` (common to all variants).

    Returns
    -------
    list of Result
        In the order of ``vehicles``. A variant that cannot be set up gets an empty result with a terminal
        ``setup_error`` event naming the problem; the others run. Memory: about
        ``variants x duration/dt x (8 + 4 x axles) x 8`` bytes.
    """
    count = len(vehicles)
    speeds = np.broadcast_to(np.asarray(speed, dtype=float), (count,))
    steers = list(steer) if isinstance(steer, list) else [steer] * count
    if len(steers) != count:
        raise SimulationError(f"steer: {len(steers)} inputs for {count} variants")
    setups, failures = [], {}
    for index, (vehicle, speed_v, steer_v) in enumerate(zip(vehicles, speeds, steers, strict=True)):
        try:
            setups.append(_setup(vehicle, model, float(speed_v), steer_v, duration, dt, hold_speed, "rk4"))
        except VdynError as exc:
            failures[index] = str(exc)
            setups.append(None)
    ready = [setup for setup in setups if setup is not None]
    results = []
    if ready:
        steps = ready[0].steps
        width = max(len(setup.axles) for setup in ready)
        n = len(ready)
        axles = np.zeros((n, width, 7))
        axles[:, :, 2] = 2.0  # null axles: no stiffness, two tires, a nominal load (no lift-off, no division by zero)
        axles[:, :, 3] = 1.0
        axles[:, :, 5] = single_track.AXLE_STIFFNESS
        left = np.zeros((n, width, VECTOR_LENGTH))
        right = np.zeros((n, width, VECTOR_LENGTH))
        for v, setup in enumerate(ready):
            a = len(setup.axles)
            axles[v, :a], left[v, :a], right[v, :a] = setup.axles, setup.left, setup.right
        states = np.zeros((n, steps + 1, single_track.N_STATES))
        accelerations = np.zeros((n, steps + 1, 2))
        channels = np.zeros((n, steps + 1, 4, width))
        report = np.zeros((n, 4), dtype=np.int64)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            single_track.integrate_batch(
                np.array([setup.state0 for setup in ready]), np.array([setup.steer for setup in ready]), dt,
                np.array([setup.params for setup in ready]), axles, left, right, SPIN_OUT_SIDESLIP, states,
                accelerations, channels, report,
            )  # fmt: skip
        results = [_result(setup, report[v], states[v], accelerations[v], channels[v]) for v, setup in enumerate(ready)]
    output, ready_results = [], iter(results)
    for index in range(count):
        if index in failures:
            output.append(
                Result(
                    np.zeros(0),
                    {},
                    {},
                    {"vehicle": str(vehicles[index])},
                    [Event("setup_error", 0.0, True, failures[index])],
                )
            )
        else:
            output.append(next(ready_results))
    return output
