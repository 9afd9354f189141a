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
from vdyn.tires.magic_formula import MagicFormulaTire
from vdyn.tires.vehicle import build_tire

MODELS = ("single_track",)
CHANNEL_UNITS = {"x": "m", "y": "m", "yaw": "rad", "vx": "m/s", "vy": "m/s", "yaw_rate": "rad/s",
                 "lateral_acceleration": "m/s^2", "longitudinal_acceleration": "m/s^2", "sideslip": "rad",
                 "steer": "rad"}  # fmt: skip
#: Gain of the built-in speed holder [1/s].
SPEED_GAIN = 5.0
#: Damping ratio of the low-speed tread damping of the wheel-spin model [-].
TREAD_DAMPING_RATIO = 0.5
#: Side slip beyond which a run stops with a spin-out event [rad].
SPIN_OUT_SIDESLIP = math.radians(45.0)


def _input_samples(steer, dt, steps):
    """An input (steer [rad], torque [N m]) at ``t_k`` and ``t_k + dt/2``: from a callable of time or a
    ``(times, values)`` pair; None is zero."""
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
            raise SimulationError("inputs: give a callable of time [s] or a (times, values) pair") from None
        if sample_times.ndim != 1 or sample_times.shape != sample_values.shape or np.any(np.diff(sample_times) <= 0):
            raise SimulationError("inputs: times must be increasing and match the values in length")
        values = np.interp(times, sample_times, sample_values)
    if not np.all(np.isfinite(values)):
        raise SimulationError("inputs: an input has non-finite values")
    return values


def _torque_samples(torques, count, dt, steps, name):
    """Axle torques [N m] at ``t_k`` and ``t_k + dt/2`` (2n+1 x axles) from one input per axle (None, a number,
    a callable of time or a ``(times, values)`` pair)."""
    samples = np.zeros((2 * steps + 1, count))
    if torques is None:
        return samples
    if len(torques) != count:
        raise SimulationError(f"{name}: give one input per axle ({count}), found {len(torques)}")
    for i, torque in enumerate(torques):
        if torque is None:
            continue
        constant = isinstance(torque, (int, float))
        samples[:, i] = float(torque) if constant else _input_samples(torque, dt, steps)
    if not np.all(np.isfinite(samples)):
        raise SimulationError(f"{name}: an input has non-finite values")
    if name == "brake_torque" and np.any(samples < 0):
        raise SimulationError("brake_torque: brake torques are magnitudes, >= 0 N m")
    return samples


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


def _spin_columns(axle, index, tire, load):
    """Wheel radius [m], axle spin inertia [kg m^2], relaxation length [m] and slip stiffness [N] per tire."""
    where = f"units[0].axles[{index}]"
    if tire is None:
        raise ModelError(f"{where}: wheel spin needs a tire (not only a cornering_stiffness)")
    per_tire = load / axle.tire_count
    if isinstance(tire, MagicFormulaTire):  # radius, relaxation length and inertia from the file
        out = tire.evaluate(per_tire, 0.0, 0.0)
        radius = axle.wheel_radius or float(out.effective_radius)
        inertia = axle.wheel_inertia or tire.parameters["IYY"]
        sigma, stiffness = float(out.relaxation_length_x), float(out.slip_stiffness)
    else:
        needed = {
            "wheel_radius": axle.wheel_radius,
            "wheel_inertia": axle.wheel_inertia,
            "tire.relaxation_length_x": tire.spec.relaxation_length_x,
        }
        missing = [name for name, value in needed.items() if value is None]
        if missing:
            raise ModelError(f"{where}: wheel spin with a {tire.name} tire needs {', '.join(missing)}")
        radius, inertia, sigma = axle.wheel_radius, axle.wheel_inertia, tire.spec.relaxation_length_x
        stiffness = float(tire.evaluate(per_tire, 0.0, 0.0).slip_stiffness)
    return radius, inertia * axle.tire_count, sigma, stiffness * axle.tire_count


def _lateral_relaxation(axle, index, tire, load):
    """Lateral relaxation length [m] of an axle's tire at its static load."""
    where = f"units[0].axles[{index}]"
    if tire is None:
        raise ModelError(f"{where}: tire relaxation needs a tire (not only a cornering_stiffness)")
    if isinstance(tire, MagicFormulaTire):
        return float(tire.evaluate(load / axle.tire_count, 0.0, 0.0).relaxation_length_y)
    if tire.spec.relaxation_length_y is None:
        raise ModelError(f"{where}: tire relaxation with a {tire.name} tire needs tire.relaxation_length_y")
    return tire.spec.relaxation_length_y


def _axle_table(vehicle: Vehicle, wheel_spin=False, relaxation=False):
    """Arrays of the single-track kernel: axle rows and the left/right tire parameter vectors."""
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
        radius, spin_inertia, sigma, damping, sigma_y = 1.0, 1.0, 1.0, 0.0, 1.0
        if relaxation:
            sigma_y = _lateral_relaxation(axle, i, build_tire(axle.tire) if axle.tire is not None else None, load)
        if wheel_spin:
            radius, spin_inertia, sigma, slip_stiffness = _spin_columns(
                axle, i, build_tire(axle.tire) if axle.tire is not None else None, load
            )
            # half-critical damping of the tread spring (slip_stiffness / sigma) on the wheel's spin inertia
            damping = TREAD_DAMPING_RATIO * 2.0 * math.sqrt(slip_stiffness / sigma * spin_inertia / radius**2)
        rows.append([axle.x, axle.steer, axle.tire_count, load, transfer[i], kind, stiffness, radius, spin_inertia,
                     sigma, damping, 1.0, sigma_y])  # fmt: skip
        left.append(left_vector)
        right.append(right_vector)
    table = np.array(rows)
    table = np.column_stack([table, table[:, 3] / table[:, 3].sum()])  # share of the aerodynamic lift
    return table, np.array(left), np.array(right), determinate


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


def _reference_integration(setup, steer):
    """The same equations by scipy's adaptive DOP853 at tight tolerances, sampled at the fixed-step times (axle
    torques interpolated linearly between their half-step samples)."""
    from scipy.integrate import solve_ivp

    times = np.arange(setup.steps + 1) * setup.dt
    half = np.arange(2 * setup.steps + 1) * (setup.dt / 2.0)
    steer_at = _steer_at(steer)
    n = len(setup.axles)
    scratch = np.empty((single_track.N_AXLE_CHANNELS, n))
    last_ax = [0.0]  # coasting: a_x of the latest evaluation

    def torques(t):
        drive = np.array([np.interp(t, half, setup.drive[:, i]) for i in range(n)])
        brake = np.array([np.interp(t, half, setup.brake[:, i]) for i in range(n)])
        return drive, brake

    def rhs(t, state):
        rate = np.empty_like(state)
        last_ax[0], _ = single_track.derivatives(
            state, steer_at(t), *torques(t), last_ax[0], setup.params, setup.axles, setup.left, setup.right, scratch,
            rate,
        )  # fmt: skip
        return rate

    solution = solve_ivp(rhs, (0.0, times[-1]), setup.state0, method="DOP853", t_eval=times, **REFERENCE_TOLERANCES)
    states = solution.y.T
    done = states.shape[0]
    accelerations = np.zeros((done, 2))
    channels = np.zeros((done, single_track.N_AXLE_CHANNELS, n))
    rate = np.empty(states.shape[1])
    for k in range(done):
        accelerations[k] = single_track.derivatives(
            states[k], setup.steer[2 * k], setup.drive[2 * k], setup.brake[2 * k], 0.0, setup.params, setup.axles,
            setup.left, setup.right, channels[k], rate,
        )  # fmt: skip
    return states, accelerations, channels, (done, 0, -1, -1)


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
    wheel_spin=False,
    drive_torque=None,
    brake_torque=None,
    tire_relaxation=False,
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
    wheel_spin : bool
        Add a wheel speed and a longitudinal tread deflection per axle (transient longitudinal slip); every axle
        needs a tire. Combine with ``hold_speed=False`` to brake or drive by torque.
    drive_torque, brake_torque : sequence, optional
        With ``wheel_spin``, one input per axle [N m, whole axle]: None, a number, a callable of time or a
        ``(times, values)`` pair; brake torques are magnitudes opposing the wheel's spin.
    tire_relaxation : bool
        Lag the slip angles with each tire's lateral relaxation length (transient lateral slip); every axle needs
        a tire (Magic Formula files carry the length; analytical tires give ``relaxation_length_y``).

    Returns
    -------
    Result
        Channels ``x, y, yaw, vx, vy, yaw_rate, lateral_acceleration, longitudinal_acceleration, sideslip,
        steer`` and per axle ``fz_<i>, fy_<i>, mz_<i>, slip_angle_<i>`` (i from 1, front to rear as in the file),
        with wheel spin also ``fx_<i>, slip_ratio_<i>, wheel_speed_<i>``; SI units; events ``divergence``,
        ``spin_out`` (terminal) and ``wheel_lift_off``.
    """
    setup = _setup(vehicle, model, speed, steer, duration, dt, hold_speed, method, wheel_spin, drive_torque,
                   brake_torque, tire_relaxation)  # fmt: skip
    states = np.zeros((setup.steps + 1, len(setup.state0)))
    accelerations = np.zeros((setup.steps + 1, 2))
    axle_channels = np.zeros((setup.steps + 1, single_track.N_AXLE_CHANNELS, len(setup.axles)))
    if controller is not None:
        if method != "rk4":
            raise SimulationError("a controller runs with method='rk4'")
        report = _closed_loop(setup, controller, control_rate, states, accelerations, axle_channels)
    elif method == "reference":
        states, accelerations, axle_channels, report = _reference_integration(setup, steer)
    else:
        report = _run(setup, setup.state0, 0, setup.steps, 0.0, states, accelerations, axle_channels)
    return _result(setup, report, states, accelerations, axle_channels)


def _run(setup, state, start, stop, ax, states, accelerations, axle_channels):
    """The compiled loop over steps ``start`` to ``stop`` (writing into the arrays from row ``start``)."""
    inputs = slice(2 * start, 2 * stop + 1)
    rows = slice(start, stop + 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return single_track.integrate(
            state, setup.steer[inputs], setup.drive[inputs], setup.brake[inputs], setup.dt, setup.params,
            setup.axles, setup.left, setup.right, SPIN_OUT_SIDESLIP, states[rows], accelerations[rows],
            axle_channels[rows], ax,
        )  # fmt: skip


SIGNALS = ("x", "y", "yaw", "vx", "vy", "yaw_rate")


def _closed_loop(setup, controller, control_rate, states, accelerations, axle_channels):
    """Integrate in chunks of one control period, calling the Python controller between them."""
    if not control_rate > 0:
        raise SimulationError(f"control_rate = {control_rate}: must be > 0 Hz")
    period = max(1, int(round(1.0 / (control_rate * setup.dt))))
    open_loop = setup.steer.copy()
    state, ax, start, lift_off = setup.state0.copy(), 0.0, 0, -1
    while True:
        signals = {"time": start * setup.dt, **dict(zip(SIGNALS, state[:6].tolist(), strict=True))}
        if start > 0:
            signals |= {"lateral_acceleration": float(accelerations[start, 1])}
        try:
            command = float(controller(signals).get("steer", 0.0))
        except Exception as exc:  # a user's controller: report it as a clear error
            raise SimulationError(f"controller failed at t = {signals['time']:.3f} s: {exc}") from exc
        stop = min(start + period, setup.steps)
        setup.steer[2 * start : 2 * stop + 1] = open_loop[2 * start : 2 * stop + 1] + command
        done, code, at, lift = _run(setup, state, start, stop, ax, states, accelerations, axle_channels)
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
    drive: np.ndarray
    brake: np.ndarray
    state0: np.ndarray
    params: np.ndarray
    axles: np.ndarray
    left: np.ndarray
    right: np.ndarray
    wheel_spin: bool
    metadata: dict


def _setup(vehicle, model, speed, steer, duration, dt, hold_speed, method, wheel_spin=False, drive_torque=None,
           brake_torque=None, tire_relaxation=False) -> _Setup:  # fmt: skip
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
    if not wheel_spin and (drive_torque is not None or brake_torque is not None):
        raise SimulationError("drive_torque and brake_torque act through wheel spin: set wheel_spin=True")
    steps = int(round(duration / dt))
    axles, left, right, determinate = _axle_table(vehicle, wheel_spin, tire_relaxation)
    count = len(axles)
    drive = _torque_samples(drive_torque, count, dt, steps, "drive_torque")
    brake = _torque_samples(brake_torque, count, dt, steps, "brake_torque")
    # brake torque is smoothed over |omega| < 2 T dt / I so the locked wheel stays stable at this step
    axles[:, 11] = np.maximum(2.0 * brake.max(axis=0, initial=0.0) * dt / axles[:, 8], 1e-3)
    unit = vehicle.units[0]
    state0 = [0.0, 0.0, 0.0, speed, 0.0, 0.0]
    if wheel_spin:
        state0 += list(speed / axles[:, 7]) + [0.0] * count
    if tire_relaxation:
        state0 += [0.0] * count
    metadata = {
        "vehicle": vehicle.name,
        "model": model,
        "tires": [axle.tire.model if axle.tire else "axle cornering stiffness" for axle in unit.axles],
        "speed": speed,
        "duration": duration,
        "dt": dt,
        "method": method,
        "hold_speed": hold_speed,
        "wheel_spin": wheel_spin,
        "tire_relaxation": tire_relaxation,
        "load_transfer": bool(determinate and unit.cg_height),
        "vdyn_version": __version__,
    }
    aero = unit.aero
    drag = 0.5 * aero.air_density * aero.drag_area if aero else 0.0
    lift = 0.5 * aero.air_density * aero.lift_area if aero else 0.0
    params = [unit.mass, unit.yaw_inertia, unit.cg_height or 0.0, float(hold_speed), speed, SPEED_GAIN,
              float(wheel_spin), float(tire_relaxation), drag, lift]  # fmt: skip
    return _Setup(
        vehicle=vehicle,
        steps=steps,
        dt=dt,
        steer=_input_samples(steer, dt, steps),
        drive=drive,
        brake=brake,
        state0=np.array(state0),
        params=np.array(params),
        axles=axles,
        left=left,
        right=right,
        wheel_spin=wheel_spin,
        metadata=metadata,
    )


AXLE_OUTPUTS = (("fz", "N"), ("fy", "N"), ("mz", "N m"), ("slip_angle", "rad"))
SPIN_OUTPUTS = (("fx", "N"), ("slip_ratio", "-"), ("wheel_speed", "rad/s"))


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
    outputs = AXLE_OUTPUTS + (SPIN_OUTPUTS if setup.wheel_spin else ())
    for i in range(len(setup.vehicle.units[0].axles)):
        for row, (name, unit_name) in enumerate(outputs):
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
        As for :func:`simulate` (common to all variants; no wheel spin in batches yet).

    Returns
    -------
    list of Result
        In the order of ``vehicles``. A variant that cannot be set up gets an empty result with a terminal
        ``setup_error`` event naming the problem; the others run. Memory: about
        ``variants x duration/dt x (8 + 7 x axles) x 8`` bytes.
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
        axles = np.zeros((n, width, single_track.N_AXLE_COLUMNS))
        # null axles: no stiffness, two tires, a nominal load (no lift-off), unit radius, inertia and lengths
        axles[:, :, [2, 3, 7, 8, 9, 11, 12]] = [2.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
        axles[:, :, 5] = single_track.AXLE_STIFFNESS
        left = np.zeros((n, width, VECTOR_LENGTH))
        right = np.zeros((n, width, VECTOR_LENGTH))
        for v, setup in enumerate(ready):
            a = len(setup.axles)
            axles[v, :a], left[v, :a], right[v, :a] = setup.axles, setup.left, setup.right
        states = np.zeros((n, steps + 1, single_track.N_STATES))
        accelerations = np.zeros((n, steps + 1, 2))
        channels = np.zeros((n, steps + 1, single_track.N_AXLE_CHANNELS, width))
        torques = np.zeros((n, 2 * steps + 1, width))
        report = np.zeros((n, 4), dtype=np.int64)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            single_track.integrate_batch(
                np.array([setup.state0 for setup in ready]), np.array([setup.steer for setup in ready]), torques,
                torques, dt, np.array([setup.params for setup in ready]), axles, left, right, SPIN_OUT_SIDESLIP,
                states, accelerations, channels, report,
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
                )  # fmt: skip
            )
        else:
            output.append(next(ready_results))
    return output
