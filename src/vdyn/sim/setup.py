"""A run's inputs and arrays, checked: the steer and torque samples, each model's tables and parameter vector, the
initial state and the cross slope (:class:`Setup`, built by :func:`build_setup`)."""

import math
from dataclasses import dataclass

import numpy as np

from vdyn import __version__
from vdyn.errors import SimulationError
from vdyn.models import articulated, two_track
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

#: The models a single unit runs on, and the integration methods.
MODELS = tuple(MODEL_CODES)
METHODS = ("rk4", "reference")
#: Gain of the built-in speed holder [1/s].
SPEED_GAIN = 5.0


def input_samples(steer, dt, steps):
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


def torque_samples(torques, counts, dt, steps, name):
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
        samples[:, i] = float(torque) if constant else input_samples(torque, dt, steps)
    if not np.all(np.isfinite(samples)):
        raise SimulationError(f"{name}: an input has non-finite values")
    if name == "brake_torque" and np.any(samples < 0):
        raise SimulationError("brake_torque: brake torques are magnitudes, >= 0 N m")
    return samples


#: State entries that ``initial`` may set.
INITIAL = {"x": 0, "y": 1, "yaw": 2, "vy": 4, "yaw_rate": 5}


INITIAL_ROLL = {"roll": 6, "roll_rate": 7}


def set_initial(setup, initial):
    names = INITIAL | (INITIAL_ROLL if setup.code == kernel.TWO_TRACK else {})
    unknown = sorted(set(initial) - set(names))
    if unknown:
        raise SimulationError(f"initial: unknown {', '.join(unknown)}; allowed: {', '.join(names)}")
    for name, value in initial.items():
        if not math.isfinite(value):
            raise SimulationError(f"initial.{name} = {value}: must be finite")
        setup.state0[names[name]] = value


#: Largest cross slope [rad].
MAX_BANK = math.radians(45.0)


def set_bank(setup, bank):
    """Set the road's cross slope [rad] of a two-track or articulated run."""
    bank = float(bank)
    if setup.code == kernel.SINGLE_TRACK:
        raise SimulationError("bank: a cross slope needs the two_track model (or a combination)")
    if not abs(bank) <= MAX_BANK:
        raise SimulationError(f"bank = {bank:g} rad: must be within +-{MAX_BANK:.3f} rad (45 deg)")
    setup.params[articulated.BANK if setup.code == kernel.ARTICULATED else two_track.BANK] = bank


@dataclass
class Setup:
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


def build_setup(vehicle, model, speed, steer, duration, dt, hold_speed, method, wheel_spin=False, drive_torque=None,
           brake_torque=None, tire_relaxation=False, roll=True, lateral_load_transfer=True,
           road_friction=1.0) -> Setup:  # fmt: skip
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
    drive = torque_samples(drive_torque, {n: "axle"}, dt, steps, "drive_torque")
    if code == kernel.SINGLE_TRACK:
        if np.ndim(road_friction) != 0:
            raise SimulationError("road_friction: the single_track model takes one number (split-mu: two_track)")
        table, tires, determinate = single_track_arrays(vehicle, wheel_spin, tire_relaxation, road_friction)
        params += external
        brake = torque_samples(brake_torque, {n: "axle"}, dt, steps, "brake_torque")
        labels = [str(i + 1) for i in range(n)]
        inertia, smoothing = table[:, 8], 11
        load_transfer = bool(determinate and unit.cg_height)
    else:
        table, tires, extra = two_track_arrays(vehicle, wheel_spin, tire_relaxation, roll, lateral_load_transfer,
                                               road_friction)  # fmt: skip
        params += [float(roll), float(lateral_load_transfer), *extra, *external, 0.0]  # level road
        if roll and method == "rk4" and extra[2] > 0:
            check_roll_step(vehicle, dt, [math.sqrt(extra[3] / extra[2])])
        drive = np.repeat(drive / 2.0, 2, axis=1)  # open differential: equal torque to both wheels
        brake = torque_samples(brake_torque, {n: "axle", 2 * n: "wheel"}, dt, steps, "brake_torque")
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
    return Setup(
        vehicle=vehicle,
        code=code,
        steps=steps,
        dt=dt,
        steer=input_samples(steer, dt, steps),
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


def check_roll_step(vehicle, dt, frequencies):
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
                       road_friction, roll, drive_torque, brake_torque) -> Setup:  # fmt: skip
    """The setup of a combination on the articulated model: with roll when asked and the file has the roll data
    (:func:`vdyn.sim.assembly.has_roll_data`), else the yaw-plane model; with wheel spin the axles' drive and
    brake torques; tire relaxation and road friction as the two-track model's, per axle and per wheel."""
    rolling = bool(roll) and has_roll_data(vehicle)
    table, tires, units = articulated_arrays(vehicle, rolling, wheel_spin, relaxation, road_friction)
    axles = len(table)
    drive = torque_samples(drive_torque, {axles: "axle"}, dt, steps, "drive_torque")
    brake = torque_samples(brake_torque, {axles: "axle"}, dt, steps, "brake_torque")
    if wheel_spin:  # brake torque smoothed over |omega| < 2 T dt / I: a locked wheel stays stable at this step
        inertia = table[:, articulated.SPIN_INERTIA]
        table[:, articulated.BRAKE_SMOOTHING] = np.maximum(2.0 * brake.max(axis=0, initial=0.0) * dt / inertia, 1e-3)
    if rolling and method == "rk4":
        check_roll_step(vehicle, dt, [_roll_frequency(units, k, len(vehicle.units)) for k in range(len(vehicle.units))])
    aero = vehicle.units[0].aero
    drag = 0.5 * aero.air_density * aero.drag_area if aero else 0.0
    compliant = float(bool(np.any(table[:, articulated.COMPLIANCE] > 0)))
    n = len(vehicle.units)
    pitch = float(len(units) > articulated.N_UNIT * n + articulated.N_HITCH * (n - 1))  # coefficients appended
    params = np.array([float(hold_speed), speed, SPEED_GAIN, float(n), drag, float(rolling), 0.0, compliant, pitch,
                       float(wheel_spin), float(relaxation), *units])  # fmt: skip
    code = kernel.ARTICULATED
    labels = [f"{int(k) + 1}_{i + 1}" for k, i in _axle_numbers(table)]
    metadata = {"vehicle": vehicle.name, "model": "articulated", "roll": rolling, "speed": speed, "duration": duration,
                "dt": dt,
                "method": method, "hold_speed": hold_speed, "load_transfer": bool(pitch), "vdyn_version": __version__,
                "tires": [axle.tire.model if axle.tire else "axle cornering stiffness"
                          for unit in vehicle.units for axle in unit.axles]}  # fmt: skip
    metadata |= {"wheel_spin": bool(wheel_spin), "tire_relaxation": bool(relaxation),
                 "road_friction": np.asarray(road_friction, dtype=float).tolist()}  # fmt: skip
    return Setup(vehicle=vehicle, code=code, steps=steps, dt=dt, steer=input_samples(steer, dt, steps), drive=drive,
                  brake=brake, state0=initial_state(code, params, table, speed), params=params, table=table,
                  tires=tires, labels=labels, wheel_spin=bool(wheel_spin), metadata=metadata)  # fmt: skip


def _axle_numbers(table):
    """(unit, axle within the unit) of every row of an articulated axle table."""
    counts = {}
    for k in table[:, articulated.UNIT].astype(int):
        counts[k] = counts.get(k, -1) + 1
        yield k, counts[k]
