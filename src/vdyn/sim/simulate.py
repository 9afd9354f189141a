"""``vdyn.simulate``: run a vehicle model under a steer input and return a :class:`~vdyn.sim.result.Result`."""

import math
import warnings
from dataclasses import dataclass

import numpy as np
from numba.extending import is_jitted

from vdyn import __version__
from vdyn.errors import SimulationError, VdynError
from vdyn.models import articulated, single_track, two_track
from vdyn.params import load_vehicle
from vdyn.params.schema import Vehicle
from vdyn.sim import kernel
from vdyn.sim.assembly import (
    MODEL_CODES,
    articulated_arrays,
    has_roll_data,
    initial_state,
    single_track_arrays,
    two_track_arrays,
)
from vdyn.sim.result import Event, Result
from vdyn.tires.compiled import VECTOR_LENGTH

MODELS = tuple(MODEL_CODES)
CHANNEL_UNITS = {"x": "m", "y": "m", "yaw": "rad", "vx": "m/s", "vy": "m/s", "yaw_rate": "rad/s",
                 "lateral_acceleration": "m/s^2", "longitudinal_acceleration": "m/s^2", "sideslip": "rad",
                 "steer": "rad", "steering_wheel_angle": "rad", "roll": "rad", "roll_rate": "rad/s"}  # fmt: skip
#: Gain of the built-in speed holder [1/s].
SPEED_GAIN = 5.0
#: Side slip beyond which a run stops with a spin-out event [rad].
SPIN_OUT_SIDESLIP = math.radians(45.0)
#: Body roll beyond which a two-track run stops with a rollover event [rad] (also: one side's wheels all lifted).
ROLLOVER_ROLL = math.radians(30.0)
#: Articulation angle beyond which a combination's run stops with a jackknife event [rad].
JACKKNIFE_ANGLE = math.radians(90.0)
LIMITS = np.array([SPIN_OUT_SIDESLIP, ROLLOVER_ROLL, JACKKNIFE_ANGLE])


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


def _torque_samples(torques, counts, dt, steps, name):
    """Torques [N m] at ``t_k`` and ``t_k + dt/2`` (2n+1 x inputs) from one input per axle or per wheel (None,
    a number, a callable of time or a ``(times, values)`` pair); ``counts`` maps the allowed input counts to
    what they are one per."""
    count = len(torques) if torques is not None else min(counts)
    samples = np.zeros((2 * steps + 1, count))
    if torques is None:
        return samples
    if count not in counts:
        wanted = " or ".join(f"one per {what} ({n})" for n, what in counts.items())
        raise SimulationError(f"{name}: give {wanted}, found {count}")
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
    """The same equations by scipy's adaptive DOP853 at tight tolerances, sampled at the fixed-step times (torques
    interpolated linearly between their half-step samples)."""
    from scipy.integrate import solve_ivp

    times = np.arange(setup.steps + 1) * setup.dt
    half = np.arange(2 * setup.steps + 1) * (setup.dt / 2.0)
    steer_at = _steer_at(steer)
    rows = len(setup.table)
    scratch = np.empty((kernel.N_CHANNELS, rows))

    def torques(t):
        return (
            np.array([np.interp(t, half, column) for column in samples.T]) for samples in (setup.drive, setup.brake)
        )

    def rhs(t, state):
        rate = np.empty_like(state)
        kernel.model_derivatives(setup.code, state, steer_at(t), *torques(t), setup.params, setup.table, setup.tires,
                                 scratch, rate)  # fmt: skip
        return rate

    solution = solve_ivp(rhs, (0.0, times[-1]), setup.state0, method="DOP853", t_eval=times, **REFERENCE_TOLERANCES)
    states = solution.y.T
    done = states.shape[0]
    accelerations = np.zeros((done, 2))
    channels = np.zeros((done, kernel.N_CHANNELS, rows))
    rate = np.empty(states.shape[1])
    for k in range(done):
        accelerations[k] = kernel.model_derivatives(
            setup.code, states[k], setup.steer[2 * k], setup.drive[2 * k], setup.brake[2 * k], setup.params,
            setup.table, setup.tires, channels[k], rate,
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
    roll=True,
    lateral_load_transfer=True,
    road_friction=1.0,
    steering_wheel_angle=None,
    initial=None,
    controller_parameters=None,
    locked_friction=None,
    bank=0.0,
):
    """Simulate a vehicle under a steer input.

    Parameters
    ----------
    vehicle : Vehicle or str
        The vehicle, or a vehicle file / bundled name (a single unit).
    model : str
        ``single_track`` (:mod:`vdyn.models.single_track`) or ``two_track`` (:mod:`vdyn.models.two_track`: roll,
        lateral load transfer, a left and a right wheel per axle; needs each axle's ``track`` and, with roll, the
        roll parameters).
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
        dict of ``time``, ``x, y, yaw, vx, vy, yaw_rate``, the accelerations and, two-track, ``roll, roll_rate``;
        SI) and returning a dict of commands held until the next call: ``steer`` [rad] added to ``steer``;
        ``speed`` [m/s], the speed holder's set speed; ``hold_speed`` (bool) to switch the holder; ``side_force``
        [N] and ``yaw_moment`` [N m], external loads at the CG in vehicle axes (crosswind; one per unit of a
        combination); ``bank`` [rad], the road's cross slope; with wheel
        spin ``drive_torque`` and ``brake_torque`` [N m] per axle (single track) or per wheel (two-track).
        Plain Python (drivers of :mod:`vdyn.drivers`, ESC, 4WS prototypes).
        A numba-compiled controller (``@numba.njit``) runs inside the compiled loop instead:
        ``controller(time, state, accelerations, parameters, command)`` writes the steer command [rad] into
        ``command[0]``; ``state`` is the model's state vector (``x, y, yaw, vx, vy, yaw_rate, ...``, SI),
        ``accelerations`` ``(a_x, a_y)`` [m/s^2], ``parameters`` the ``controller_parameters`` array (also
        its memory).
    control_rate : float
        Calls per second of ``controller`` [Hz]; the control period is rounded to whole steps.
    controller_parameters : array, optional
        Parameters (and memory) of a compiled controller.
    locked_friction : sequence, optional
        Combinations: per axle (all units' axles in file order) the friction coefficient of its locked wheels
        [-] as an input (None, a number, a callable of time or a ``(times, values)`` pair): above 0 the axle is
        braked to lock and slides with ``mu F_z`` against its contact velocity (jackknife, trailer swing).
    bank : float
        Cross slope of the road [rad], positive down to the right of the ground's x axis (a tilt table with its
        right side low); two-track and articulated models. A controller may change it (command ``bank``). The
        acceleration channels stay the motion's; the wheel loads follow the specific force (what an
        accelerometer reads) and the road-normal gravity ``g cos(bank)``.
    wheel_spin : bool
        Add a speed and a longitudinal tread deflection per wheel (single track: per axle); every axle needs a
        tire. Combine with ``hold_speed=False`` to brake or drive by torque.
    drive_torque, brake_torque : sequence, optional
        With ``wheel_spin``, one input per axle [N m, whole axle]: None, a number, a callable of time or a
        ``(times, values)`` pair. In the two-track model the drive torque of an axle is split by an open
        differential (half to each wheel), and brake torques may also be given per wheel (left and right of each
        axle in turn); a combination takes one per axle of all its units in file order (both wheels of an axle
        spin together). Brake torques are magnitudes opposing the wheel's spin.
    tire_relaxation : bool
        Lag the slip angles with each tire's lateral relaxation length (transient lateral slip); every axle needs
        a tire (Magic Formula files carry the length; analytical tires give ``relaxation_length_y``).
    roll, lateral_load_transfer : bool
        Two-track only: the sprung mass's roll degree of freedom, and the lateral load transfer (geometric,
        unsprung and elastic); with both off and a zero track the two-track model is the single track.
    road_friction : float or sequence
        Road grip relative to the tire data [-]: a number, a ``(left, right)`` pair (split-mu) or one value per
        wheel (two-track; left and right of each axle in turn). Scales the tires' peak friction.
    steering_wheel_angle : callable or (times, values), optional
        Instead of ``steer``: the steering-wheel angle [rad], divided by the unit's ``steering_ratio``.
    initial : dict, optional
        Initial values of ``x, y, yaw`` [m, rad], ``vy`` [m/s], ``yaw_rate`` [rad/s] and (two-track) ``roll``
        [rad], ``roll_rate`` [rad/s]; the rest start at zero, the forward speed at ``speed``.

    Returns
    -------
    Result
        Channels ``x, y, yaw, vx, vy, yaw_rate, lateral_acceleration, longitudinal_acceleration, sideslip,
        steer`` (and ``steering_wheel_angle`` with the unit's ``steering_ratio``); per axle ``fz_<i>, fy_<i>,
        mz_<i>, slip_angle_<i>`` (single track, i from 1, front to rear as in the file) or per wheel
        ``fz_<i>l, fz_<i>r, ...`` and ``roll, roll_rate`` (two-track); with wheel spin also ``fx, slip_ratio,
        wheel_speed`` per axle or wheel. SI units. Events ``divergence``, ``spin_out``, ``rollover``
        (terminal) and ``wheel_lift_off``.
    """
    if not isinstance(vehicle, Vehicle):
        vehicle = load_vehicle(vehicle)
    if steering_wheel_angle is not None:
        steer = _road_wheel_steer(vehicle, steer, steering_wheel_angle)
    setup = _setup(vehicle, model, speed, steer, duration, dt, hold_speed, method, wheel_spin, drive_torque,
                   brake_torque, tire_relaxation, roll, lateral_load_transfer, road_friction)  # fmt: skip
    if locked_friction is not None:
        if setup.code != kernel.ARTICULATED or setup.wheel_spin:
            raise SimulationError("locked_friction: for combinations without wheel_spin (with it, brake_torque)")
        setup.brake[:] = _torque_samples(locked_friction, {len(setup.table): "axle"}, dt, setup.steps,
                                         "locked_friction")  # fmt: skip
        if np.any(setup.brake < 0):
            raise SimulationError("locked_friction: friction coefficients are >= 0")
    if initial:
        _set_initial(setup, initial)
    if bank:
        _set_bank(setup, bank)
    states = np.zeros((setup.steps + 1, len(setup.state0)))
    accelerations = np.zeros((setup.steps + 1, 2))
    channels = np.zeros((setup.steps + 1, kernel.N_CHANNELS, len(setup.table)))
    if controller is not None:
        if method != "rk4":
            raise SimulationError("a controller runs with method='rk4'")
        if is_jitted(controller):
            report = _compiled_loop(setup, controller, controller_parameters, control_rate, states, accelerations,
                                    channels)  # fmt: skip
        else:
            report = _closed_loop(setup, controller, control_rate, states, accelerations, channels)
    elif method == "reference":
        states, accelerations, channels, report = _reference_integration(setup, steer)
    else:
        report = _run(setup, setup.state0, 0, setup.steps, states, accelerations, channels)
    return _result(setup, report, states, accelerations, channels)


def _road_wheel_steer(vehicle, steer, steering_wheel_angle):
    """The steer input [rad] from a steering-wheel angle input and the unit's steering ratio."""
    ratio = vehicle.units[0].steering_ratio
    if steer is not None:
        raise SimulationError("give steer (road wheel) or steering_wheel_angle, not both")
    if ratio is None:
        raise SimulationError(f"{vehicle.name}: a steering-wheel input needs units[0].steering_ratio")
    if callable(steering_wheel_angle):
        return lambda t: np.asarray(steering_wheel_angle(t), dtype=float) / ratio
    try:
        times, values = steering_wheel_angle
    except (TypeError, ValueError):
        raise SimulationError("steering_wheel_angle: give a callable of time [s] or a (times, values) pair") from None
    return times, np.asarray(values, dtype=float) / ratio


#: State entries that ``initial`` may set.
INITIAL = {"x": 0, "y": 1, "yaw": 2, "vy": 4, "yaw_rate": 5}
INITIAL_ROLL = {"roll": 6, "roll_rate": 7}


def _set_initial(setup, initial):
    names = INITIAL | (INITIAL_ROLL if setup.code == kernel.TWO_TRACK else {})
    unknown = sorted(set(initial) - set(names))
    if unknown:
        raise SimulationError(f"initial: unknown {', '.join(unknown)}; allowed: {', '.join(names)}")
    for name, value in initial.items():
        if not math.isfinite(value):
            raise SimulationError(f"initial.{name} = {value}: must be finite")
        setup.state0[names[name]] = value


def _run(setup, state, start, stop, states, accelerations, channels):
    """The compiled loop over steps ``start`` to ``stop`` (writing into the arrays from row ``start``)."""
    inputs = slice(2 * start, 2 * stop + 1)
    rows = slice(start, stop + 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return kernel.INTEGRATE[setup.code](
            state, setup.steer[inputs], setup.drive[inputs], setup.brake[inputs], setup.dt, setup.params,
            setup.table, setup.tires, LIMITS, states[rows], accelerations[rows], channels[rows],
        )  # fmt: skip


SIGNALS = ("x", "y", "yaw", "vx", "vy", "yaw_rate")


#: Commands a controller may return, besides ``steer``.
COMMANDS = ("steer", "speed", "hold_speed", "drive_torque", "brake_torque", "side_force", "yaw_moment", "bank")
#: Largest cross slope [rad].
MAX_BANK = math.radians(45.0)


def _set_bank(setup, bank):
    """Set the road's cross slope [rad] of a two-track or articulated run."""
    bank = float(bank)
    if setup.code == kernel.SINGLE_TRACK:
        raise SimulationError("bank: a cross slope needs the two_track model (or a combination)")
    if not abs(bank) <= MAX_BANK:
        raise SimulationError(f"bank = {bank:g} rad: must be within +-{MAX_BANK:.3f} rad (45 deg)")
    setup.params[articulated.BANK if setup.code == kernel.ARTICULATED else two_track.BANK] = bank


def _apply(setup, command, start, stop, open_loop):
    """Write a controller's commands into the inputs of steps ``start`` to ``stop``."""
    unknown = set(command) - set(COMMANDS)
    if unknown:
        raise SimulationError(f"controller returned unknown commands {sorted(unknown)}; allowed: {', '.join(COMMANDS)}")
    rows = slice(2 * start, 2 * stop + 1)
    setup.steer[rows] = open_loop[rows] + float(command.get("steer", 0.0))
    hold, set_speed = (articulated.HOLD, articulated.SET_SPEED) if setup.code == kernel.ARTICULATED else (3, 4)
    if "speed" in command:
        setup.params[set_speed] = float(command["speed"])
    if "hold_speed" in command:
        setup.params[hold] = float(bool(command["hold_speed"]))
    if "bank" in command:
        _set_bank(setup, command["bank"])
    for offset, name in enumerate(("side_force", "yaw_moment")):
        if name not in command:
            continue
        if setup.code == kernel.ARTICULATED:  # one value per unit, or one for the lead unit
            values = np.atleast_1d(np.asarray(command[name], dtype=float))
            units = len(setup.vehicle.units)
            if values.size not in (1, units):
                raise SimulationError(f"controller: {name} needs one value or one per unit ({units})")
            for k, value in enumerate(values):
                setup.params[articulated.N_HEAD + articulated.N_UNIT * k + 7 + offset] = value
        else:
            setup.params[(two_track.SIDE_FORCE if setup.code == kernel.TWO_TRACK else 10) + offset] = float(
                command[name])  # fmt: skip
    for name, target in (("drive_torque", setup.drive), ("brake_torque", setup.brake)):
        if name in command:
            if not setup.wheel_spin:
                raise SimulationError(f"controller: {name} needs wheel_spin=True")
            values = np.asarray(command[name], dtype=float)
            if values.shape != (target.shape[1],) or not np.all(np.isfinite(values)):
                raise SimulationError(f"controller: {name} needs {target.shape[1]} finite values")
            target[rows] = np.abs(values) if name == "brake_torque" else values


def _control_period(setup, control_rate):
    if not control_rate > 0:
        raise SimulationError(f"control_rate = {control_rate}: must be > 0 Hz")
    return max(1, int(round(1.0 / (control_rate * setup.dt))))


def _compiled_loop(setup, controller, parameters, control_rate, states, accelerations, channels):
    """The whole closed loop compiled: the model's step loop in chunks with the compiled controller between."""
    period = _control_period(setup, control_rate)
    parameters = np.zeros(0) if parameters is None else np.asarray(parameters, dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return kernel.closed_loop(
            kernel.INTEGRATE[setup.code], controller, parameters, period, setup.state0, setup.steer, setup.drive,
            setup.brake, setup.dt, setup.params, setup.table, setup.tires, LIMITS, states, accelerations, channels,
        )  # fmt: skip


def _closed_loop(setup, controller, control_rate, states, accelerations, channels):
    """Integrate in chunks of one control period, calling the Python controller between them."""
    period = _control_period(setup, control_rate)
    open_loop = setup.steer.copy()
    state, start, lift_off = setup.state0.copy(), 0, -1
    while True:
        signals = {"time": start * setup.dt, **dict(zip(SIGNALS, state[:6].tolist(), strict=True))}
        if setup.code == kernel.TWO_TRACK:
            signals |= {"roll": float(state[6]), "roll_rate": float(state[7])}
        if start > 0:
            signals |= {"lateral_acceleration": float(accelerations[start, 1]),
                        "longitudinal_acceleration": float(accelerations[start, 0])}  # fmt: skip
        try:
            command = controller(signals)
        except Exception as exc:  # a user's controller: report it as a clear error
            raise SimulationError(f"controller failed at t = {signals['time']:.3f} s: {exc}") from exc
        stop = min(start + period, setup.steps)
        _apply(setup, command, start, stop, open_loop)
        done, code, at, lift = _run(setup, state, start, stop, states, accelerations, channels)
        if lift >= 0 and lift_off < 0:
            lift_off = start + lift
        if code or stop == setup.steps:
            return start + done, code, (start + at if code else -1), lift_off
        state, start = states[stop].copy(), stop


@dataclass
class _Setup:
    """Everything a run needs, checked: the vehicle, the kernel's arrays and the metadata."""

    vehicle: Vehicle
    code: int
    steps: int
    dt: float
    steer: np.ndarray
    drive: np.ndarray
    brake: np.ndarray
    state0: np.ndarray
    params: np.ndarray
    table: np.ndarray
    tires: np.ndarray
    labels: list
    wheel_spin: bool
    metadata: dict


def _setup(vehicle, model, speed, steer, duration, dt, hold_speed, method, wheel_spin=False, drive_torque=None,
           brake_torque=None, tire_relaxation=False, roll=True, lateral_load_transfer=True,
           road_friction=1.0) -> _Setup:  # fmt: skip
    if not isinstance(vehicle, Vehicle):
        vehicle = load_vehicle(vehicle)
    if model not in MODELS:
        raise SimulationError(f"model {model!r} is not available; models: {', '.join(MODELS)}")
    if vehicle.is_combination and model not in ("single_track", "articulated"):
        raise SimulationError(
            f"{vehicle.name}: a combination runs on the articulated (single-track) model, not {model}"
        )
    if not vehicle.is_combination and model == "articulated":
        model = "single_track"  # one unit: the articulated model is the single track
    if method not in METHODS:
        raise SimulationError(f"method {method!r}: use one of {', '.join(METHODS)}")
    if not speed > 0 or not duration > 0 or not dt > 0:
        raise SimulationError(f"speed = {speed}, duration = {duration}, dt = {dt}: all must be > 0")
    if not wheel_spin and (drive_torque is not None or brake_torque is not None):
        raise SimulationError("drive_torque and brake_torque act through wheel spin: set wheel_spin=True")
    steps = int(round(duration / dt))
    if vehicle.is_combination:
        return _articulated_setup(vehicle, speed, steer, duration, dt, hold_speed, method, steps, wheel_spin,
                                  tire_relaxation, road_friction, roll, drive_torque, brake_torque)  # fmt: skip
    code = MODEL_CODES[model]
    unit = vehicle.units[0]
    n = len(unit.axles)
    aero = unit.aero
    drag = 0.5 * aero.air_density * aero.drag_area if aero else 0.0
    lift = 0.5 * aero.air_density * aero.lift_area if aero else 0.0
    params = [unit.mass, unit.yaw_inertia, unit.cg_height or 0.0, float(hold_speed), speed, SPEED_GAIN,
              float(wheel_spin), float(tire_relaxation), drag, lift]  # fmt: skip
    external = [0.0, 0.0]  # side force [N] and yaw moment [N m] from the controller (crosswind)
    drive = _torque_samples(drive_torque, {n: "axle"}, dt, steps, "drive_torque")
    if code == kernel.SINGLE_TRACK:
        if np.ndim(road_friction) != 0:
            raise SimulationError("road_friction: the single_track model takes one number (split-mu: two_track)")
        table, tires, determinate = single_track_arrays(vehicle, wheel_spin, tire_relaxation, road_friction)
        params += external
        brake = _torque_samples(brake_torque, {n: "axle"}, dt, steps, "brake_torque")
        labels = [str(i + 1) for i in range(n)]
        inertia, smoothing = table[:, 8], 11
        load_transfer = bool(determinate and unit.cg_height)
    else:
        table, tires, extra = two_track_arrays(vehicle, wheel_spin, tire_relaxation, roll, lateral_load_transfer,
                                               road_friction)  # fmt: skip
        params += [float(roll), float(lateral_load_transfer), *extra, *external, 0.0]  # level road
        if roll and method == "rk4" and extra[2] > 0:
            _check_roll_step(vehicle, dt, [math.sqrt(extra[3] / extra[2])])
        drive = np.repeat(drive / 2.0, 2, axis=1)  # open differential: equal torque to both wheels
        brake = _torque_samples(brake_torque, {n: "axle", 2 * n: "wheel"}, dt, steps, "brake_torque")
        if brake.shape[1] == n:
            brake = np.repeat(brake / 2.0, 2, axis=1)
        labels = [f"{i + 1}{side}" for i in range(n) for side in "lr"]
        inertia, smoothing = table[:, two_track.INERTIA], two_track.BRAKE_SMOOTHING
        load_transfer = bool(unit.cg_height) and (lateral_load_transfer or bool(np.any(table[:, two_track.PITCH])))
    # brake torque is smoothed over |omega| < 2 T dt / I so the locked wheel stays stable at this step
    table[:, smoothing] = np.maximum(2.0 * brake.max(axis=0, initial=0.0) * dt / inertia, 1e-3)
    params = np.array(params)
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
        "load_transfer": load_transfer,
        "road_friction": np.asarray(road_friction, dtype=float).tolist(),
        "vdyn_version": __version__,
    }
    if code == kernel.TWO_TRACK:
        metadata |= {"roll": roll, "lateral_load_transfer": lateral_load_transfer}
    return _Setup(
        vehicle=vehicle,
        code=code,
        steps=steps,
        dt=dt,
        steer=_input_samples(steer, dt, steps),
        drive=drive,
        brake=brake,
        state0=initial_state(code, params, table, speed),
        params=params,
        table=table,
        tires=tires,
        labels=labels,
        wheel_spin=wheel_spin,
        metadata=metadata,
    )


#: Largest roll natural frequency times step accepted [-].
ROLL_STEP_LIMIT = 1.4


def _check_roll_step(vehicle, dt, frequencies):
    """Refuse a step too long for the stiffest roll mode (natural frequencies [rad/s]): RK4 is stable to
    ``|lambda dt|`` of about 2.8; the margin of :data:`ROLL_STEP_LIMIT` covers the modes of coupled units."""
    stiffest = max(frequencies, default=0.0)
    if stiffest * dt > ROLL_STEP_LIMIT:
        raise SimulationError(f"{vehicle.name}: the roll mode ({stiffest / (2 * math.pi):.0f} Hz) is too stiff for "
                              f"dt = {dt:g} s; use dt <= {ROLL_STEP_LIMIT / stiffest:.2g} s")  # fmt: skip


def _roll_frequency(entries, k, units):
    """Roll natural frequency [rad/s] of unit ``k`` of an articulated vehicle on its suspension and hitches."""
    base = articulated.N_UNIT * k
    sprung, arm, inertia, stiffness = entries[base + 2 : base + 6]
    hitches = entries[articulated.N_UNIT * units :]
    coupling = sum(hitches[articulated.N_HITCH * j + 2] for j in (k - 1, k) if 0 <= j < units - 1)
    return math.sqrt((stiffness + coupling) / (inertia + sprung * arm**2))


def _articulated_setup(vehicle, speed, steer, duration, dt, hold_speed, method, steps, wheel_spin, relaxation,
                       road_friction, roll, drive_torque, brake_torque) -> _Setup:  # fmt: skip
    """The setup of a combination on the articulated model: with roll when asked and the file has the roll data
    (:func:`vdyn.sim.assembly.has_roll_data`), else the yaw-plane model; with wheel spin the axles' drive and
    brake torques."""
    if relaxation or np.any(np.asarray(road_friction) != 1.0):
        raise SimulationError(f"{vehicle.name}: the articulated model has no tire relaxation or road friction yet")
    rolling = bool(roll) and has_roll_data(vehicle)
    table, tires, units = articulated_arrays(vehicle, rolling, wheel_spin)
    axles = len(table)
    drive = _torque_samples(drive_torque, {axles: "axle"}, dt, steps, "drive_torque")
    brake = _torque_samples(brake_torque, {axles: "axle"}, dt, steps, "brake_torque")
    if wheel_spin:  # brake torque smoothed over |omega| < 2 T dt / I: a locked wheel stays stable at this step
        inertia = table[:, articulated.SPIN_INERTIA]
        table[:, articulated.BRAKE_SMOOTHING] = np.maximum(2.0 * brake.max(axis=0, initial=0.0) * dt / inertia, 1e-3)
    if rolling and method == "rk4":
        _check_roll_step(
            vehicle, dt, [_roll_frequency(units, k, len(vehicle.units)) for k in range(len(vehicle.units))]
        )
    aero = vehicle.units[0].aero
    drag = 0.5 * aero.air_density * aero.drag_area if aero else 0.0
    compliant = float(bool(np.any(table[:, articulated.COMPLIANCE] > 0)))
    n = len(vehicle.units)
    pitch = float(len(units) > articulated.N_UNIT * n + articulated.N_HITCH * (n - 1))  # coefficients appended
    params = np.array([float(hold_speed), speed, SPEED_GAIN, float(n), drag, float(rolling), 0.0, compliant, pitch,
                       float(wheel_spin), *units])  # fmt: skip
    code = kernel.ARTICULATED
    labels = [f"{int(k) + 1}_{i + 1}" for k, i in _axle_numbers(table)]
    metadata = {"vehicle": vehicle.name, "model": "articulated", "roll": rolling, "speed": speed, "duration": duration,
                "dt": dt,
                "method": method, "hold_speed": hold_speed, "load_transfer": bool(pitch), "vdyn_version": __version__,
                "tires": [axle.tire.model if axle.tire else "axle cornering stiffness"
                          for unit in vehicle.units for axle in unit.axles]}  # fmt: skip
    metadata["wheel_spin"] = bool(wheel_spin)
    return _Setup(vehicle=vehicle, code=code, steps=steps, dt=dt, steer=_input_samples(steer, dt, steps), drive=drive,
                  brake=brake, state0=initial_state(code, params, table, speed), params=params, table=table,
                  tires=tires, labels=labels, wheel_spin=bool(wheel_spin), metadata=metadata)  # fmt: skip


def _axle_numbers(table):
    """(unit, axle within the unit) of every row of an articulated axle table."""
    counts = {}
    for k in table[:, articulated.UNIT].astype(int):
        counts[k] = counts.get(k, -1) + 1
        yield k, counts[k]


def _load_transfer_ratio(right, left):
    """``sum(F_z,right - F_z,left) / sum(F_z)`` over the given wheels (columns) [-]: 1 when the left side has
    lifted, -1 the right."""
    total = right.sum(axis=1) + left.sum(axis=1)
    return np.divide(right.sum(axis=1) - left.sum(axis=1), total, out=np.zeros_like(total), where=total > 0)


def _unit_channels(setup, states):
    """Position, yaw, yaw rate and lateral acceleration of every trailing unit, and the articulation angles."""
    units = len(setup.vehicle.units)
    channels, units_of = {}, {}
    yaw_lead = states[:, 2]
    previous = yaw_lead
    for k in range(1, units):
        motion = np.array([articulated.unit_motion(state, setup.params, k) for state in states])
        x, y, vx, vy, yaw, rate = motion.T
        c, s = np.cos(yaw), np.sin(yaw)
        ax_ground, ay_ground = (np.gradient(v, setup.dt) if len(v) > 1 else np.zeros_like(v) for v in (vx, vy))
        channels |= {f"x_{k + 1}": x, f"y_{k + 1}": y, f"yaw_{k + 1}": yaw, f"yaw_rate_{k + 1}": rate,
                     f"lateral_acceleration_{k + 1}": -ax_ground * s + ay_ground * c,
                     f"articulation_{k}": np.arctan2(np.sin(previous - yaw), np.cos(previous - yaw))}  # fmt: skip
        units_of |= {f"x_{k + 1}": "m", f"y_{k + 1}": "m", f"yaw_{k + 1}": "rad", f"yaw_rate_{k + 1}": "rad/s",
                     f"lateral_acceleration_{k + 1}": "m/s^2", f"articulation_{k}": "rad"}  # fmt: skip
        previous = yaw
    return channels, units_of


AXLE_OUTPUTS = (("fz", "N"), ("fy", "N"), ("mz", "N m"), ("slip_angle", "rad"))
SPIN_OUTPUTS = (("fx", "N"), ("slip_ratio", "-"), ("wheel_speed", "rad/s"))


def _result(setup: _Setup, report, states, accelerations, channels_by_row) -> Result:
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
    ratio = setup.vehicle.units[0].steering_ratio
    if ratio:
        channels["steering_wheel_angle"] = ratio * channels["steer"]
    if setup.code == kernel.TWO_TRACK:
        channels |= {"roll": states[:, 6], "roll_rate": states[:, 7]}
        loads = channels_by_row[:done, 0]  # wheels: left on even, right on odd rows
        channels["load_transfer_ratio"] = _load_transfer_ratio(loads[:, 1::2], loads[:, 0::2])
    units = {name: CHANNEL_UNITS.get(name, "-") for name in channels}
    if setup.code == kernel.ARTICULATED:
        extra, extra_units = _unit_channels(setup, states)
        channels |= extra
        units |= extra_units
        if setup.params[articulated.ROLL] > 0:
            n = len(setup.vehicle.units)
            base = 4 + 2 * n
            for k in range(n):
                suffix = "" if k == 0 else f"_{k + 1}"
                channels |= {f"roll{suffix}": states[:, base + k], f"roll_rate{suffix}": states[:, base + n + k]}
                units |= {f"roll{suffix}": "rad", f"roll_rate{suffix}": "rad/s"}
            for i, label in enumerate(setup.labels):
                for row, side in ((4, "l"), (5, "r")):
                    channels[f"fz_{label}{side}"] = channels_by_row[:done, row, i]
                    units[f"fz_{label}{side}"] = "N"
            unit_of = setup.table[:, articulated.UNIT].astype(int)
            for k in range(n):
                mine = unit_of == k
                suffix = "" if k == 0 else f"_{k + 1}"
                channels[f"load_transfer_ratio{suffix}"] = _load_transfer_ratio(
                    channels_by_row[:done, 5][:, mine], channels_by_row[:done, 4][:, mine]
                )
                units[f"load_transfer_ratio{suffix}"] = "-"
    spin_rows = (6, 7, 8) if setup.code == kernel.ARTICULATED else (4, 5, 6)  # after the wheel loads
    outputs = list(zip((0, 1, 2, 3), AXLE_OUTPUTS, strict=True))
    outputs += list(zip(spin_rows, SPIN_OUTPUTS, strict=True)) if setup.wheel_spin else []
    for i, label in enumerate(setup.labels):
        for row, (name, unit_name) in outputs:
            channels[f"{name}_{label}"] = channels_by_row[:done, row, i]
            units[f"{name}_{label}"] = unit_name
    events = []
    if lift_off >= 0:
        where = "a wheel" if setup.code == kernel.TWO_TRACK else "an axle"
        events.append(Event("wheel_lift_off", lift_off * dt, False, f"the load of {where} reached zero"))
    if code == kernel.DIVERGENCE:
        events.append(Event("divergence", event_step * dt, True, "non-finite state; the run stopped"))
    elif code == kernel.SPIN_OUT:
        events.append(
            Event("spin_out", event_step * dt, True, f"side slip beyond {math.degrees(SPIN_OUT_SIDESLIP):.0f} deg")
        )
    elif code == kernel.JACKKNIFE:
        detail = f"an articulation angle beyond {math.degrees(JACKKNIFE_ANGLE):.0f} deg"
        events.append(Event("jackknife", event_step * dt, True, detail))
    elif code == kernel.ROLLOVER:
        detail = f"all wheels of one side lifted or roll beyond {math.degrees(ROLLOVER_ROLL):.0f} deg"
        events.append(Event("rollover", event_step * dt, True, detail))
    return Result(time, channels, units, dict(setup.metadata), events)


#: Kernel rows that pad a variant with fewer axles in a batch: unloaded-free null axles or wheels that carry a
#: nominal load and produce no force.
_NULL_ROWS = {
    kernel.SINGLE_TRACK: {2: 2.0, 3: 1.0, 5: single_track.AXLE_STIFFNESS, 7: 1.0, 8: 1.0, 9: 1.0, 11: 1.0, 12: 1.0},
    kernel.ARTICULATED: {articulated.TIRES: 2.0, articulated.LOAD: 1.0, articulated.KIND: single_track.AXLE_STIFFNESS,
                         articulated.TRACK: 1.0, articulated.RADIUS: 1.0, articulated.SPIN_INERTIA: 1.0,
                         articulated.SIGMA_X: 1.0, articulated.BRAKE_SMOOTHING: 1.0},
    kernel.TWO_TRACK: {two_track.TIRES: 1.0, two_track.LOAD: 1.0, two_track.KIND: single_track.AXLE_STIFFNESS,
                       two_track.RADIUS: 1.0, two_track.INERTIA: 1.0, two_track.SIGMA_X: 1.0,
                       two_track.BRAKE_SMOOTHING: 1.0, two_track.SIGMA_Y: 1.0, two_track.ACKERMANN_BASE: 1.0},
}  # fmt: skip


def simulate_batch(vehicles, speed=20.0, steer=None, duration=5.0, dt=1e-3, hold_speed=True, model="single_track",
                   **options):  # fmt: skip
    """Simulate many variants at once, spread over all cores; each result equals its single :func:`simulate` run.

    Parameters
    ----------
    vehicles : sequence of (Vehicle or str)
        The variants: single units (their axle counts may differ) and combinations (articulated model), run in
        groups of one state layout.
    speed : float or sequence of float
        Speed of all variants or of each [m/s].
    steer : input or sequence of inputs, optional
        One steer input for all (a callable or a ``(times, values)`` pair) or a list with one per variant.
    duration, dt, hold_speed, model
        As for :func:`simulate` (common to all variants).
    **options
        ``wheel_spin``, ``tire_relaxation``, ``roll``, ``lateral_load_transfer``, ``road_friction`` as for
        :func:`simulate`, common to all variants (no torque inputs or controllers in batches).

    Returns
    -------
    list of Result
        In the order of ``vehicles``. A variant that cannot be set up gets an empty result with a terminal
        ``setup_error`` event naming the problem; the others run. Memory: about
        ``variants x duration/dt x (10 + 7 x wheels) x 8`` bytes.
    """
    allowed = {"wheel_spin", "tire_relaxation", "roll", "lateral_load_transfer", "road_friction"}
    if set(options) - allowed:
        raise SimulationError(f"simulate_batch: unknown options {sorted(set(options) - allowed)}")
    count = len(vehicles)
    speeds = np.broadcast_to(np.asarray(speed, dtype=float), (count,))
    steers = list(steer) if isinstance(steer, list) else [steer] * count
    if len(steers) != count:
        raise SimulationError(f"steer: {len(steers)} inputs for {count} variants")
    setups, failures = [], {}
    for index, (vehicle, speed_v, steer_v) in enumerate(zip(vehicles, speeds, steers, strict=True)):
        try:
            setups.append(_setup(vehicle, model, float(speed_v), steer_v, duration, dt, hold_speed, "rk4", **options))
        except VdynError as exc:
            failures[index] = str(exc)
            setups.append(None)
    groups = {}  # variants of one model and state layout run together (combinations: by their unit count)
    for index, setup in enumerate(setups):
        if setup is not None:
            groups.setdefault((setup.code, len(setup.params), len(setup.state0)), []).append(index)
    results = {}
    for members in groups.values():
        results |= dict(zip(members, _run_batch([setups[i] for i in members], dt), strict=True))
    output = []
    for index in range(count):
        if index in failures:
            event = Event("setup_error", 0.0, True, failures[index])
            output.append(Result(np.zeros(0), {}, {}, {"vehicle": str(vehicles[index])}, [event]))
        else:
            output.append(results[index])
    return output


def _run_batch(ready, dt):
    """Pad the variants to a common table size, run them in one compiled batch and build their results."""
    code, steps, n = ready[0].code, ready[0].steps, len(ready)
    width = max(len(setup.table) for setup in ready)
    columns = ready[0].table.shape[1]
    table = np.zeros((n, width, columns))
    for column, value in _NULL_ROWS[code].items():
        table[:, :, column] = value
    tire_rows = max(len(setup.tires) for setup in ready)
    tires = np.zeros((n, tire_rows, VECTOR_LENGTH))
    params = np.array([setup.params for setup in ready])
    if code in (kernel.TWO_TRACK, kernel.ARTICULATED):  # one state layout: compliance states if any variant has them
        flag = two_track.COMPLIANT if code == kernel.TWO_TRACK else articulated.COMPLIANT
        params[:, flag] = params[:, flag].max()
    for v, setup in enumerate(ready):
        table[v, : len(setup.table)] = setup.table
        tires[v, : len(setup.tires)] = setup.tires
    state0 = np.array([initial_state(code, params[v], table[v], setup.state0[3]) for v, setup in enumerate(ready)])
    states = np.zeros((n, steps + 1, state0.shape[1]))
    accelerations = np.zeros((n, steps + 1, 2))
    channels = np.zeros((n, steps + 1, kernel.N_CHANNELS, width))
    torques = np.zeros((n, 2 * steps + 1, width))
    report = np.zeros((n, 4), dtype=np.int64)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        kernel.INTEGRATE_BATCH[code](
            state0, np.array([setup.steer for setup in ready]), torques, torques, dt, params, table, tires,
            LIMITS, states, accelerations, channels, report,
        )  # fmt: skip
    return [_result(setup, report[v], states[v], accelerations[v], channels[v]) for v, setup in enumerate(ready)]
