"""Heavy-vehicle tests: static rollover threshold, rearward amplification and high-speed transient offtracking in
a single lane change (ISO 14791), low-speed offtracking and swept path in a 90 degree turn, and the yaw damping of
the rearmost unit. Defaults follow the Australian performance-based standards (NTC, *Performance Based
Standards Scheme: The Standards and Vehicle Assessment Rules*, 2008), kept as options."""

import math

import numpy as np

from vdyn.drivers import Polyline, Stanley
from vdyn.errors import SimulationError
from vdyn.maneuvers.base import Maneuver, Option
from vdyn.maneuvers.transient import amplitude_for, scaled_to
from vdyn.maneuvers.turn import circle_run
from vdyn.metrics.offtracking import kinematic_poses
from vdyn.params.static import body, unit_extent
from vdyn.sim import simulate
from vdyn.sim.assembly import has_roll_data
from vdyn.sim.channels import axle_label, unit_poses, unit_suffix
from vdyn.sim.setup import MAX_BANK
from vdyn.units import DEG, KPH, G


def _point(pose, x, lateral=0.0):
    """Ground position ``(x, y)`` [m] over time of the point ``x`` ahead of and ``lateral`` left of the CG of the
    unit at ``pose``."""
    cx, cy, yaw = pose
    c, s = np.cos(yaw), np.sin(yaw)
    return cx + x * c - lateral * s, cy + x * s + lateral * c


def _axle_paths(vehicle, poses):
    """Ground paths ``(x, y)`` [m] over time of the lead unit's foremost axle centre and of the rearmost unit's
    rearmost axle centre."""
    front_x = max(axle.x for axle in vehicle.units[0].axles)
    rear_x = min(axle.x for axle in vehicle.units[-1].axles)
    return _point(poses[0], front_x), _point(poses[-1], rear_x)


#: Spacing of the points kept of a ground path for the offtracking measures [m].
PATH_SPACING = 0.1


def _thinned(x, y):
    """The points of a ground path :data:`PATH_SPACING` apart along it."""
    travelled = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    _, keep = np.unique(np.floor(travelled / PATH_SPACING), return_index=True)
    return x[keep], y[keep]


def _rollover_model(vehicle, model, name):
    """The model a rollover test runs: the articulated model with roll for a combination, the two-track model
    for a single unit."""
    if vehicle.is_combination:
        if not has_roll_data(vehicle):
            raise SimulationError(f"{name}: {vehicle.name} needs the roll keys of every unit, axle and fifth wheel "
                                  "(docs/articulated.md)")  # fmt: skip
        return "articulated"
    if model != "two_track":
        raise SimulationError(f"{name}: a single unit needs the two-track model (roll and wheel loads)")
    return model


def _all_lifted(vehicle, result):
    """Index of the first sample at which the left wheels of every axle but the steer axles have lifted (or a
    unit rolled over), None if they never do."""
    inner = np.ones(len(result.time), dtype=bool)
    for k, unit in enumerate(vehicle.units):
        for i, axle in enumerate(unit.axles):
            if axle.steer == 0.0:  # a left turn, or a table low on the right, unloads the left wheels
                inner &= result[f"fz_{axle_label(vehicle, k, i)}l"] <= 0.0
    if any(event.name == "rollover" for event in result.events):  # a unit's side lifted: the run ended there
        inner[-1] = True
    return int(np.argmax(inner)) if np.any(inner) else None


class StaticRolloverThreshold(Maneuver):
    """Static rollover threshold by slowly increasing steer (two-track model of a single unit, articulated model
    with roll of a combination): the steer ramps at the test speed until the inner wheels of every axle but the
    steer axles have lifted; the SRT is the lead unit's lateral acceleration then, in g."""

    name = "static-rollover-threshold"
    title = "Static rollover threshold (ramp steer)"
    standard = "SAE J2180 / NTC PBS static rollover threshold, simulated ramp steer"
    default_speed = 60.0 * KPH
    default_model = "two_track"
    options = (
        Option("steer_rate", 0.5, "deg/s", "road-wheel steer rate of the ramp"),
        Option("duration", 60.0, "s", "longest ramp"),
        Option("dt", 2e-3, "s", "integration step"),
    )

    def _run(self, vehicle, model, speed, o, progress):
        model = _rollover_model(vehicle, model, self.name)
        rate = o["steer_rate"] * DEG
        result = simulate(vehicle, model=model, speed=speed, steer=lambda t: rate * np.asarray(t),
                          duration=o["duration"], dt=o["dt"])  # fmt: skip
        progress(1, 1)
        peak = float(np.max(result["lateral_acceleration"]))
        at = _all_lifted(vehicle, result)
        if at is None:  # the tires slide before the vehicle rolls over: no threshold from this test
            metrics = {"static_rollover_threshold_g": None, "max_lateral_acceleration_g": peak / G}
            note = f"no wheel lift: the tires saturate first (largest lateral acceleration {peak / G:.3f} g)"
            return {"ramp_steer": result}, metrics, [note]
        ay = float(result["lateral_acceleration"][at])
        metrics = {"static_rollover_threshold_g": ay / G, "lift_time": float(result.time[at]),
                   "roll_at_threshold_deg": float(result["roll"][at]) / DEG,
                   "max_lateral_acceleration_g": peak / G}  # fmt: skip
        return {"ramp_steer": result}, metrics, ["SRT when the inner wheels of all non-steer axles have lifted"]


#: Heading hold on the tilt table: steer [rad] per heading [rad] and per yaw rate [rad/s].
HEADING_GAIN, HEADING_DAMPING = 5.0, 1.0


class TiltTable(Maneuver):
    """Static rollover threshold on a simulated tilt table: the vehicle stands on a platform whose right side
    lowers at ``tilt_rate`` until the uphill wheels of every axle but the steer axles have lifted; the
    tilt-table ratio ``tan(angle)`` then is the SRT estimate, in g (SAE J2180). The tires hold the vehicle by
    their slip, so it rolls forward at walking pace, its heading held along the platform's axis (it drifts
    slowly downhill, unaccelerated); the platform's gravity gives it no longitudinal pull."""

    name = "tilt-table"
    title = "Static rollover threshold (tilt table)"
    standard = "SAE J2180 tilt-table ratio; NTC PBS static rollover threshold"
    default_speed = 2.0
    default_model = "two_track"
    options = (
        Option("tilt_rate", 0.5, "deg/s", "tilt rate of the platform"),
        Option("duration", 90.0, "s", "longest tilt"),
        Option("dt", 2e-3, "s", "integration step"),
    )

    def _run(self, vehicle, model, speed, o, progress):
        model = _rollover_model(vehicle, model, self.name)
        rate = o["tilt_rate"] * DEG

        def controller(signals):  # heading held at zero; the platform tilting
            steer = -HEADING_GAIN * signals["yaw"] - HEADING_DAMPING * signals["yaw_rate"]
            return {"steer": steer, "bank": min(rate * signals["time"], MAX_BANK)}

        result = simulate(vehicle, model=model, speed=speed, controller=controller, duration=o["duration"],
                          dt=o["dt"])  # fmt: skip
        progress(1, 1)
        at = _all_lifted(vehicle, result)
        if at is None:
            reached = min(rate * float(result.time[-1]), MAX_BANK)
            note = f"no wheel lift up to {reached / DEG:.1f} deg of tilt (tan = {math.tan(reached):.3f})"
            return {"tilt": result}, {"static_rollover_threshold_g": None}, [note]
        angle = min(rate * float(result.time[at]), MAX_BANK)
        metrics = {"static_rollover_threshold_g": math.tan(angle), "tilt_angle_deg": angle / DEG,
                   "roll_at_threshold_deg": float(result["roll"][at]) / DEG}  # fmt: skip
        return {"tilt": result}, metrics, ["tilt-table ratio tan(angle) when the uphill wheels of all non-steer "
                                           "axles have lifted"]  # fmt: skip


class RearwardAmplification(Maneuver):
    """ISO 14791 single-sine lane change: a full sine of steer at ``frequency`` whose amplitude gives the lead
    unit a peak lateral acceleration of ``lateral_acceleration``; rearward amplification is the rearmost unit's
    peak lateral acceleration over the lead unit's; high-speed transient offtracking is the largest lateral
    overshoot of the rearmost axle's path beyond the steer axle's final lateral position."""

    name = "rearward-amplification"
    title = "Rearward amplification and transient offtracking (single lane change)"
    standard = "ISO 14791:2000; NTC PBS rearward amplification and high-speed transient offtracking"
    default_speed = 88.0 * KPH
    options = (
        Option("frequency", 0.4, "Hz", "steer frequency of the single sine"),
        Option("lateral_acceleration", 0.15 * G, "m/s^2", "peak lateral acceleration of the lead unit"),
        Option("start", 1.0, "s", "start of the steer"),
        Option("settle", 8.0, "s", "time simulated after the steer"),
        Option("dt", 2e-3, "s", "integration step"),
    )

    def _run(self, vehicle, model, speed, o, progress):
        amplitude = amplitude_for(vehicle, speed, o["lateral_acceleration"])
        period = 1.0 / o["frequency"]

        def run(amplitude):
            def steer(t):
                t = np.asarray(t) - o["start"]
                return np.where((t >= 0) & (t <= period), amplitude * np.sin(2 * np.pi * t / period), 0.0)

            duration = o["start"] + period + o["settle"]
            return simulate(vehicle, model=model, speed=speed, steer=steer, duration=duration, dt=o["dt"])

        def peak(result):
            return float(np.max(np.abs(result["lateral_acceleration"])))

        amplitude, result = scaled_to(o["lateral_acceleration"], amplitude, run, peak, progress, self.name)
        lead_peak = peak(result)
        suffix = unit_suffix(len(vehicle.units) - 1)
        rear_peak = float(np.max(np.abs(result[f"lateral_acceleration{suffix}"])))
        (front_x, front_y), (rear_x, rear_y) = _axle_paths(vehicle, unit_poses(result, len(vehicle.units)))
        offset = float(front_y[-1])  # the lane change's lateral offset of the steer axle
        overshoot = float(np.max(np.sign(offset) * (rear_y - offset))) if offset else 0.0
        metrics = {"rearward_amplification": rear_peak / lead_peak, "lead_peak_lateral_acceleration": lead_peak,
                   "rear_peak_lateral_acceleration": rear_peak, "steering_amplitude_deg": amplitude / DEG,
                   "high_speed_transient_offtracking": max(overshoot, 0.0), "lateral_offset": offset}  # fmt: skip
        return {"lane_change": result}, metrics, []


class LowSpeedOfftracking(Maneuver):
    """Low-speed 90 degree turn: the steer axle's centre follows an arc of ``radius`` (PBS: 12.5 m to the outer
    steer wheel, here to the axle centre less half its track) between straights at walking speed. Offtracking
    is the largest distance of the rearmost axle centre's path inside the steer axle centre's path; the swept
    path width the largest distance inside the path of the lead unit's outer front corner of any unit's inner
    side at its axles (body width: ``width``, default the widest track plus a tire). Both are measured to the
    nearest point of the path, so radially on the arc, over the whole run (long combinations cut in most after
    the steer axle has left the arc). The same measures of the no-slip kinematics along the steer axle's path
    (:mod:`vdyn.metrics.offtracking`) are ``kinematic_offtracking`` and ``kinematic_swept_path_width``."""

    name = "low-speed-offtracking"
    title = "Low-speed offtracking and swept path (90 degree turn)"
    standard = "NTC PBS low-speed swept path (90 deg turn, 12.5 m outer steer-wheel radius); SAE J695 offtracking"
    default_speed = 5.0 * KPH
    options = (
        Option("radius", 12.5, "m", "outer steer-wheel radius of the turn"),
        Option("dt", 5e-3, "s", "integration step"),
    )

    def _run(self, vehicle, model, speed, o, progress):
        lead = vehicle.units[0]
        steer_axle = max(lead.axles, key=lambda axle: axle.x)
        radius = o["radius"] - (steer_axle.track or 2.0) / 2
        length = sum(unit.axle_positions[0] - unit.axle_positions[-1] for unit in vehicle.units) + 10.0
        approach = np.linspace(-length, 0.0, 60)
        arc = np.linspace(0.0, math.pi / 2, 90)[1:]
        exit_ = np.linspace(0.0, length + 20.0, 60)[1:]
        px = np.concatenate([approach, radius * np.sin(arc), np.full(len(exit_), radius)])
        py = np.concatenate([np.zeros(len(approach)), radius * (1 - np.cos(arc)), radius + exit_])
        start = -length  # the steer axle starts on the approach straight
        path = Polyline(px - start - steer_axle.x, py)  # ground frame: the CG starts at the origin
        driver = Stanley(path, steer_axle.x, gain=1.0)
        distance = 2 * length + 20.0 + radius * math.pi / 2
        result = simulate(vehicle, model=model, speed=speed, controller=driver, duration=distance / speed, dt=o["dt"])
        progress(1, 1)
        poses = unit_poses(result, len(vehicle.units))
        offtracking, swept = _low_speed_measures(vehicle, poses)
        front = _axle_paths(vehicle, poses)[0]
        kinematic = _low_speed_measures(vehicle, kinematic_poses(vehicle, *front, float(result["yaw"][0])))
        metrics = {"low_speed_offtracking": offtracking, "swept_path_width": swept,
                   "kinematic_offtracking": kinematic[0], "kinematic_swept_path_width": kinematic[1],
                   "turn_radius_axle": radius,
                   "max_articulation_deg": max((float(np.max(np.abs(result[f"articulation_{j}"]))) / DEG
                                                for j in range(1, len(vehicle.units))), default=0.0)}  # fmt: skip
        return {"turn": result}, metrics, ["the steer axle's centre is driven by a Stanley path follower"]


def _low_speed_measures(vehicle, poses):
    """Offtracking and swept path width [m] (see :class:`LowSpeedOfftracking`) of the units at ``poses``."""
    lead = vehicle.units[0]
    front, rear = (_thinned(*points) for points in _axle_paths(vehicle, poses))
    outer = Polyline(*_thinned(*_point(poses[0], unit_extent(vehicle, 0)[0], -body(lead).width / 2)))
    offtracking = float(np.nanmax(Polyline(*front).offsets(*rear)))
    swept = 0.0
    for pose, unit in zip(poses, vehicle.units, strict=True):
        for axle in unit.axles:
            inner = _thinned(*_point(pose, axle.x, body(unit).width / 2))
            swept = max(swept, float(np.nanmax(outer.offsets(*inner))))
    return max(offtracking, 0.0), swept


#: Peak pairs (one period apart) averaged for the yaw damping ratio.
PEAK_PAIRS = 6


class YawDamping(Maneuver):
    """Yaw damping of the rearmost unit after a pulse steer (PBS yaw damping coefficient): the mean damping
    ratio ``d / sqrt(4 pi^2 + d^2)`` of the logarithmic decrements ``d`` between the rearmost unit's yaw-rate
    peaks one period apart, over up to :data:`PEAK_PAIRS` pairs after the first (forced) peak."""

    name = "yaw-damping"
    title = "Yaw damping of the rearmost unit (pulse steer)"
    standard = "NTC PBS yaw damping coefficient"
    default_speed = 100.0 * KPH
    options = (
        Option("width", 0.5, "s", "width of the steer pulse"),
        Option("lateral_acceleration", 0.1 * G, "m/s^2", "steady-state equivalent of the pulse amplitude"),
        Option("record", 15.0, "s", "record length"),
        Option("dt", 2e-3, "s", "integration step"),
    )

    def _run(self, vehicle, model, speed, o, progress):
        amplitude = amplitude_for(vehicle, speed, o["lateral_acceleration"])
        start, width = 0.5, o["width"]
        pulse = lambda t: amplitude * np.clip(1 - np.abs(np.asarray(t) - start - width / 2) / (width / 2), 0, 1)  # noqa: E731
        result = simulate(vehicle, model=model, speed=speed, steer=pulse, duration=o["record"], dt=o["dt"])
        progress(1, 1)
        signal = result[f"yaw_rate{unit_suffix(len(vehicle.units) - 1)}"][result.time > start + width]
        peaks = [abs(signal[i]) for i in range(1, len(signal) - 1)
                 if abs(signal[i]) >= abs(signal[i - 1]) and abs(signal[i]) > abs(signal[i + 1])
                 and abs(signal[i]) > 1e-3 * np.max(np.abs(signal))][1:]  # fmt: skip  # the first is still forced
        ratios = [math.log(peaks[i] / peaks[i + 2]) for i in range(min(len(peaks) - 2, PEAK_PAIRS))]  # full periods
        damping = [d / math.sqrt(4 * math.pi**2 + d**2) for d in ratios]
        metrics = {"peaks": len(peaks), "yaw_damping_ratio": float(np.mean(damping)) if damping else None}
        return {"pulse": result}, metrics, ["log decrement of the rearmost unit's yaw-rate peaks, one period apart"]


class JackknifeBraking(Maneuver):
    """Braking in a turn to lock (jackknife and trailer-swing onset): from a steady circle the steering is held,
    the drive is cut and the chosen axles lock, sliding with ``friction`` against their contact velocity. Locked
    tractor drive axles jackknife the tractor; locked trailer axles swing the trailer out. Combinations only."""

    name = "jackknife-braking"
    title = "Jackknife and trailer swing under locked-wheel braking in a turn"
    standard = "braking in a turn to wheel lock (ISO 7975 start, heavy-vehicle variant)"
    uses_speed = False
    options = (
        Option("radius", 100.0, "m", "circle radius"),
        Option("lateral_acceleration", 2.0, "m/s^2", "lateral acceleration of the initial steady circle"),
        Option("locked", "drive", "-", "which axles lock: drive (the tractor's unsteered), trailer, all"),
        Option("friction", 0.8, "-", "sliding friction of the locked wheels"),
        Option("settle", 8.0, "s", "time on the circle before the wheels lock"),
        Option("after", 4.0, "s", "time simulated after"),
        Option("dt", 2e-3, "s", "integration step"),
    )

    def _run(self, vehicle, model, speed, o, progress):
        if not vehicle.is_combination:
            raise SimulationError(f"{self.name}: for combinations (articulated vehicles)")
        choice = {"drive": lambda k, axle: k == 0 and axle.steer == 0.0, "trailer": lambda k, axle: k > 0,
                  "all": lambda k, axle: True}  # fmt: skip
        if o["locked"] not in choice:
            raise SimulationError(f"{self.name}: locked = {o['locked']!r}; use one of {', '.join(choice)}")
        t0, mu = o["settle"], o["friction"]
        locked = [(lambda t: mu * (np.asarray(t) >= t0)) if choice[o["locked"]](k, axle) else None
                  for k, unit in enumerate(vehicle.units) for axle in unit.axles]  # fmt: skip
        result, _, _ = circle_run(vehicle, model, o, lambda elapsed: {"hold_speed": False}, locked_friction=locked)
        progress(1, 1)
        time = result.time
        angle = result[f"articulation_{len(vehicle.units) - 1}"]  # the last hitch
        before = float(np.interp(t0, time, angle))
        change = np.abs(angle[time >= t0] - before)
        onset = (
            time[time >= t0][np.argmax(change > math.radians(10.0))] - t0
            if np.any(change > math.radians(10.0))
            else None
        )
        metrics = {"articulation_t0_deg": before / DEG, "max_articulation_change_deg": float(np.max(change)) / DEG,
                   "onset_time_10deg": onset, "events": [event.name for event in result.events]}  # fmt: skip
        for delay, tag in ((1.0, "1s"), (2.0, "2s")):
            if t0 + delay <= time[-1]:
                metrics[f"articulation_change_{tag}_deg"] = (float(np.interp(t0 + delay, time, angle)) - before) / DEG
        signed = angle[time >= t0] - before
        metrics["jackknife"] = bool(np.max(signed) > math.radians(30.0) or
                                    any(e.name == "jackknife" for e in result.events))  # fmt: skip
        metrics["trailer_swing"] = bool(np.min(signed) < -math.radians(10.0))  # the trailer swings out of the turn
        return {"jackknife": result}, metrics, [f"locked: {o['locked']} axles at mu {mu:g}; the last hitch's angle"]
