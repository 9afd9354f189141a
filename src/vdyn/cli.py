"""The ``vdyn`` command line: the top layer, presenting what the layers below compute.

Errors a user can cause (missing file, bad YAML, invalid values) print one message and exit with status 1,
never a traceback.
"""

import functools
import json
import os
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from vdyn.errors import VdynError
from vdyn.units import DEG, KPH, G, kph_to_mps, mps_to_kph

app = typer.Typer(
    help=(
        "vdyn: vehicle handling dynamics for cars and heavy trucks.\n\n"
        "Describe a vehicle in a YAML file (or pick a bundled one with `vdyn vehicles`), check it with "
        "`vdyn check`, and see how it handles with `vdyn analyze`: understeer gradient, characteristic and "
        "critical speed, yaw-rate gains, natural frequency and damping, step-response metrics, and for "
        "tractor-semitrailers and A-doubles the jackknife / sway onset. `vdyn simulate` runs the nonlinear "
        "models (single track, two-track with roll, articulated combinations); `vdyn run` runs a standard test "
        "(ISO 4138, 7401, 3888, 7975, 9816, FMVSS 126, NHTSA fishhook, and the heavy-vehicle rollover, "
        "rearward amplification, offtracking, yaw damping and jackknife tests: `vdyn run --list`); `vdyn suite` "
        "runs the standard set into one HTML report; `vdyn tire` reads Magic Formula property files: "
        "coefficients and their check, curves, point evaluation."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
console = Console()
error_console = Console(stderr=True)


def _show_version(value: bool):
    if value:
        from vdyn import __version__

        console.print(f"vdyn {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=_show_version, is_eager=True, help="Show the version and exit.")
    ] = False,
):
    """vdyn: vehicle handling dynamics for cars and heavy trucks."""


class SpeedUnit(StrEnum):
    kph = "kph"
    mps = "mps"


def user_errors(command):
    """Turn vdyn errors into one red message on stderr and exit status 1; anything else is an internal error
    (exit status 2, traceback only with ``VDYN_DEBUG=1``)."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        try:
            return command(*args, **kwargs)
        except VdynError as exc:
            error_console.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False)
            raise typer.Exit(1) from None
        except Exception as exc:
            if os.environ.get("VDYN_DEBUG"):
                raise
            error_console.print(
                f"[bold red]internal error:[/] {escape(type(exc).__name__)}: {escape(str(exc))} "
                "(set VDYN_DEBUG=1 for the traceback, and please report it)",
                highlight=False,
            )
            raise typer.Exit(2) from None

    return wrapper


def parse_numbers(text: str, option: str) -> list[float]:
    """``"0,0.05,0.1"`` -> floats; a clear error names the option."""
    from vdyn.errors import ParameterError

    try:
        values = [float(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise ParameterError(f"{option} {text!r}: give comma-separated numbers, e.g. 60,80,100") from None
    if not values:
        raise ParameterError(f"{option}: give at least one number")
    return values


def parse_speeds(text: str, unit: SpeedUnit) -> list[float]:
    """``"60,80,100"`` in ``unit`` -> speeds [m/s]."""
    from vdyn.errors import ParameterError

    values = parse_numbers(text, "--speed")
    if any(not value > 0 for value in values):
        raise ParameterError(f"--speed {text!r}: every speed must be > 0")
    return [kph_to_mps(value) if unit is SpeedUnit.kph else value for value in values]


def _fmt(value, scale=1.0, digits=3):
    return "-" if value is None else f"{value * scale:.{digits}g}"


VehicleArg = Annotated[str, typer.Argument(help="Vehicle file (YAML) or bundled vehicle name (see `vdyn vehicles`).")]


@app.command()
@user_errors
def analyze(
    vehicle: VehicleArg,
    speed: Annotated[str, typer.Option(help="Comma-separated forward speeds.")] = "40,60,80,100,120",
    units: Annotated[SpeedUnit, typer.Option(help="Unit of --speed.")] = SpeedUnit.kph,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object (SI units, speeds in m/s).")] = False,
    plot: Annotated[Path | None, typer.Option(help="Write PNG plots into this directory.")] = None,
):
    """Linear handling analysis: steady state, stability, gains and step metrics at each speed."""
    from vdyn.linear import analyze as run_analysis
    from vdyn.params import load_vehicle

    model = load_vehicle(vehicle)
    speeds = parse_speeds(speed, units)
    result = run_analysis(model, speeds)
    if plot is not None:
        from vdyn.plots.linear import write_linear_plots

        paths = write_linear_plots(model, speeds, plot)
        if not as_json:
            console.print(f"wrote {len(paths)} plots to {plot}")
    if as_json:
        print(json.dumps(result, indent=2))
        return
    _print_analysis(model, result)


def _print_analysis(vehicle, result):
    console.print(f"[bold]{vehicle.name}[/]  ({result['units_count']} unit{'s' if result['units_count'] > 1 else ''})")
    k = result["understeer_gradient"]
    summary = Table(show_header=False, box=None)
    summary.add_row(
        "understeer gradient",
        f"{k * 1e3:.4g} mrad/(m/s^2) = {result['understeer_gradient_deg_per_g']:.3g} deg/g",
    )
    summary.add_row("effective wheelbase", f"{result['effective_wheelbase']:.4g} m")
    for key, label in (
        ("characteristic_speed", "characteristic speed"),
        ("critical_speed", "critical speed"),
    ):
        if key in result:
            value = result[key]
            summary.add_row(label, "-" if value is None else f"{value:.4g} m/s = {mps_to_kph(value):.4g} km/h")
    if "static_margin" in result:
        summary.add_row("stability factor", f"{result['stability_factor']:.4g} s^2/m^2")
        summary.add_row("neutral steer point", f"{result['neutral_steer_point']:+.3g} m from the CG (+ forward)")
        summary.add_row("static margin", f"{result['static_margin'] * 100:.3g} % of the wheelbase")
    else:
        mode = result["unstable_mode"]
        summary.add_row("unstable mode", mode or f"none up to {result['critical_speed_search_range'][1]:.0f} m/s")
        for j, unit in enumerate(result["units"][1:], start=2):
            summary.add_row(
                f"unit {j} (trailing)",
                f"wheelbase {unit['wheelbase']:.4g} m, understeer coefficient "
                f"{unit['understeer_coefficient'] * G / DEG:.3g} deg/g",
            )
    console.print(summary)
    table = Table(title="per speed (gains per rad of steer input)")
    table.add_column("speed [km/h]", justify="right")
    table.add_column("r/δ [1/s]", justify="right")
    table.add_column("a_y/δ [g/deg]", justify="right")
    table.add_column("β/δ [-]", justify="right")
    single = result["units_count"] == 1
    if single:
        for label in ("f_n [Hz]", "ζ [-]", "T_r [s]", "T_peak [s]", "overshoot [%]"):
            table.add_column(label, justify="right")
    else:
        table.add_column("θ/δ per hitch [-]", justify="right")
        table.add_column("max Re λ [1/s]", justify="right")
    for point in result["speeds"]:
        row = [
            f"{point['speed'] / KPH:.4g}",
            _fmt(point["yaw_rate_gain"]),
            _fmt(point["lateral_acceleration_gain"], DEG / G),
            _fmt(point["sideslip_gain"]),
        ]
        if single:
            step = point["step"]
            row += [
                _fmt(point["natural_frequency"], 1 / (2 * 3.141592653589793)),
                _fmt(point["damping_ratio"]),
                _fmt(step["yaw_rate_response_time"]),
                _fmt(step["yaw_rate_peak_time"]),
                _fmt(step["yaw_rate_overshoot"], 100.0),
            ]
        else:
            row += [
                ", ".join(_fmt(gain) for gain in point["articulation_gain"]),
                f"{point['eigenvalues'][0][0]:.3g}",
            ]
        table.add_row(*row)
    console.print(table)


@app.command()
@user_errors
def vehicles():
    """List the bundled example vehicles."""
    from vdyn.params import bundled_vehicles, load_vehicle

    table = Table(title="bundled vehicles (use the name wherever a vehicle file is expected)")
    table.add_column("name", no_wrap=True, style="bold")
    table.add_column("units")
    table.add_column("axles", justify="right")
    table.add_column("vehicle")
    for name, path in sorted(bundled_vehicles().items()):
        vehicle = load_vehicle(path)
        table.add_row(
            name,
            " + ".join(unit.name for unit in vehicle.units),
            str(sum(len(unit.axles) for unit in vehicle.units)),
            vehicle.name + (f": {vehicle.description}" if vehicle.description else ""),
        )
    console.print(table)


def _tire_label(axle) -> str:
    count = f"{axle.tire_count} x "
    if axle.tire is None:
        return count + "-"
    return count + (Path(axle.tire.file).name if axle.tire.model == "magic_formula" else axle.tire.model)


@app.command()
@user_errors
def check(vehicle: VehicleArg):
    """Validate a vehicle file and print derived quantities: wheelbases, static loads, effective wheelbase."""
    from vdyn.linear import steady_state_handling
    from vdyn.params import load_vehicle
    from vdyn.params.static import static_loads, wheelbase

    model = load_vehicle(vehicle)
    loads = static_loads(model)
    handling = steady_state_handling(model)
    if any(axle.tire is not None for unit in model.units for axle in unit.axles):
        from vdyn.tires import with_tire_stiffness

        model = with_tire_stiffness(model)
    console.print(f"[bold green]valid[/]: {model.name}" + (f" — {model.source}" if model.source else ""))
    for j, unit in enumerate(model.units):
        console.print(
            f"[bold]unit {j + 1}: {unit.name}[/]  mass {unit.mass:g} kg, yaw inertia {unit.yaw_inertia:g} kg m^2, "
            f"wheelbase {wheelbase(unit):.3f} m"
        )
        table = Table(box=None)
        suspension = any(axle.roll_stiffness is not None for axle in unit.axles)
        columns = ("axle", "x [m]", "C [kN/rad]", "steer [-]", "static load [kN]", "[t]", "tires")
        for column in columns + (("roll stiffness [kN m/rad]", "lateral stiffness [kN/m]") if suspension else ()):
            table.add_column(column, justify="right")
        for i, axle in enumerate(unit.axles):
            load = loads.axles[j][i]
            cells = [axle.name or str(i + 1), f"{axle.x:+.3f}", f"{axle.cornering_stiffness / 1e3:g}",
                     f"{axle.steer:g}", _fmt(load, 1e-3, 4), _fmt(load, 1 / (1e3 * G), 4),
                     _tire_label(axle)]  # fmt: skip
            if suspension:  # given, or from the supplier terms of its suspension
                cells += [_fmt(axle.roll_stiffness, 1e-3, 4), _fmt(axle.lateral_stiffness, 1e-3, 4)]
            table.add_row(*cells)
        console.print(table)
    for k, hitch in enumerate(model.hitches):
        console.print(
            f"hitch {k + 1} ({hitch.name or hitch.kind or 'hitch'}): {hitch.x_leading:+.3f} m on unit {k + 1}, "
            f"{hitch.x_trailing:+.3f} m on unit {k + 2}; static load {_fmt(loads.hitches[k], 1e-3, 4)} kN"
            + (f", {hitch.height:g} m high" if hitch.height else "")
        )
    console.print(f"effective wheelbase (steady turning, lead unit): {handling.effective_wheelbase:.4f} m")


class SteerProfile(StrEnum):
    step = "step"
    sine = "sine"
    lane_change = "lane-change"
    double_lane_change = "double-lane-change"


def steer_profile(profile: SteerProfile, amplitude, frequency, start):
    """Open-loop steer input [rad] of time: a step, a sine, a lane change (one full sine period: one lane over)
    or a double lane change (that period, then its negative: over and back)."""
    import numpy as np

    def step(t):
        return np.where(t >= start, amplitude, 0.0)

    def sine(t):
        return np.where(t >= start, amplitude * np.sin(2 * np.pi * frequency * (t - start)), 0.0)

    period = 1.0 / frequency

    def lane_change(t):
        return np.where(t < start + period, sine(t), 0.0)

    def double_lane_change(t):
        return np.where(t < start + period, sine(t), -lane_change(t - period))

    profiles = {
        SteerProfile.step: step,
        SteerProfile.sine: sine,
        SteerProfile.lane_change: lane_change,
        SteerProfile.double_lane_change: double_lane_change,
    }
    return profiles[profile]


class VehicleModel(StrEnum):
    single_track = "single-track"
    two_track = "two-track"


@app.command("simulate")
@user_errors
def simulate_command(
    vehicle: VehicleArg,
    model: Annotated[VehicleModel, typer.Option(help="Vehicle model.")] = VehicleModel.single_track,
    speed: Annotated[float, typer.Option(help="Forward speed (held).")] = 80.0,
    units: Annotated[SpeedUnit, typer.Option(help="Unit of --speed.")] = SpeedUnit.kph,
    steer: Annotated[SteerProfile, typer.Option(help="Open-loop steer input.")] = SteerProfile.step,
    amplitude: Annotated[float, typer.Option(help="Road-wheel steer amplitude [deg].")] = 1.0,
    frequency: Annotated[float, typer.Option(help="Frequency of sine and lane change [Hz].")] = 0.5,
    start: Annotated[float, typer.Option(help="Start of the input [s].")] = 1.0,
    duration: Annotated[float, typer.Option(help="Simulated time [s].")] = 10.0,
    dt: Annotated[float, typer.Option(help="Integration step [s].")] = 1e-3,
    out: Annotated[Path | None, typer.Option(help="Write run.csv, run.parquet and run.png here.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print a JSON summary.")] = False,
    animate: Annotated[
        bool, typer.Option(help="With --out: also run.gif (top view, and rear view of roll) and run_top_view.png.")
    ] = False,
):
    """Nonlinear run under an open-loop steer: summary, time histories, plots.

    Single units on the single-track or the two-track model with roll; combinations on the articulated model
    (with roll when the file has the roll data); --animate adds a top view (GIF with a rear view of roll, and PNG)."""
    import numpy as np

    from vdyn.sim import simulate

    speed_mps = parse_speeds(str(speed), units)[0]
    result = simulate(
        vehicle,
        model=model.value.replace("-", "_"),
        speed=speed_mps,
        steer=steer_profile(steer, amplitude * DEG, frequency, start),
        duration=duration,
        dt=dt,
    )
    summary = {
        "vehicle": result.metadata["vehicle"],
        "speed": speed_mps,
        "duration_simulated": float(result.time[-1]) if len(result.time) else 0.0,
        "peak_yaw_rate": float(np.max(np.abs(result["yaw_rate"]))),
        "peak_lateral_acceleration": float(np.max(np.abs(result["lateral_acceleration"]))),
        "peak_sideslip": float(np.max(np.abs(result["sideslip"]))),
        "final_yaw_rate": float(result["yaw_rate"][-1]),
        **({"peak_roll": float(np.max(np.abs(result["roll"])))} if "roll" in result.channels else {}),
        **(
            {
                "peak_articulation": float(
                    max(np.max(np.abs(result[name])) for name in result.channels if name.startswith("articulation_"))
                )
            }
            if "articulation_1" in result.channels
            else {}
        ),
        "events": [{"name": event.name, "time": event.time, "detail": event.detail} for event in result.events],
    }
    if out is not None:
        from vdyn.plots.sim import write_time_histories

        out.mkdir(parents=True, exist_ok=True)
        result.to_csv(out / "run.csv")
        result.to_parquet(out / "run.parquet")
        write_time_histories(result, out / "run.png", f"{summary['vehicle']}: {steer.value} steer")
        if animate:
            from vdyn.params import load_vehicle
            from vdyn.plots import pyplot
            from vdyn.plots.animation import top_view_strip, write_animation

            car = load_vehicle(vehicle)
            figure = top_view_strip(result, car)
            figure.savefig(out / "run_top_view.png", dpi=100)
            pyplot().close(figure)
            write_animation(result, car, out / "run.gif")
    if as_json:
        print(json.dumps(summary, indent=2))
        return
    table = Table(
        show_header=False, box=None, title=f"{summary['vehicle']}: {steer.value} steer at {speed:g} {units.value}"
    )
    table.add_row("peak yaw rate", f"{summary['peak_yaw_rate'] / DEG:.4g} deg/s")
    table.add_row(
        "peak lateral acceleration",
        f"{summary['peak_lateral_acceleration']:.4g} m/s^2 = {summary['peak_lateral_acceleration'] / G:.3g} g",
    )
    table.add_row("peak side slip", f"{summary['peak_sideslip'] / DEG:.4g} deg")
    if "peak_roll" in summary:
        table.add_row("peak roll", f"{summary['peak_roll'] / DEG:.4g} deg")
    if "peak_articulation" in summary:
        table.add_row("peak articulation", f"{summary['peak_articulation'] / DEG:.4g} deg")
    table.add_row("events", ", ".join(f"{e['name']} at {e['time']:.2f} s" for e in summary["events"]) or "none")
    console.print(table)
    if out is not None:
        console.print(f"wrote run.csv, run.parquet, run.png{' and the top view' if animate else ''} to {out}")


def _progress(label):
    """A rich progress bar on stderr and its ``progress(done, total)`` callback."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    bar = Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                   TimeElapsedColumn(), console=error_console, transient=True)  # fmt: skip
    task = bar.add_task(label, total=None)

    def update(done, total):
        bar.update(task, completed=done, total=total)

    return bar, update


def _parse_settings(settings):
    """``["name=value", ...]`` -> options dict (values stay text; the manoeuvre converts its numbers)."""
    options = {}
    for item in settings or []:
        name, equals, value = item.partition("=")
        if not equals or not name:
            raise VdynError(f"--set {item!r}: write name=value")
        options[name.strip().replace("-", "_")] = value.strip()
    return options


def _run_maneuver(name, vehicle, model, speed, settings):
    from vdyn import maneuvers

    maneuver = maneuvers.get(name)
    bar, update = _progress(f"{name} on {vehicle}")
    with bar:
        return maneuver.run(vehicle, model=model, speed=speed, progress=update, **settings)


def _write_outputs(result, out):
    """Time histories, metrics.json, PNG plots and report.html of one manoeuvre result."""
    from vdyn.plots.maneuvers import write_figures
    from vdyn.report.html import write_report

    out.mkdir(parents=True, exist_ok=True)
    result.write(out)
    images = write_figures(result, out)
    write_report(out / "report.html", f"{result.title}: {result.vehicle}", [(result, images)])


def _metrics_table(result):
    from vdyn.report.html import scalar_metrics

    table = Table(show_header=False, box=None, title=f"{result.title}: {result.vehicle}", caption=result.standard)
    for key, value in scalar_metrics(result.metrics).items():
        table.add_row(key, f"{value:.4g}" if isinstance(value, float) else str(value))
    return table


def _model_name(model):
    return model.value.replace("-", "_") if model is not None else None


@app.command("run")
@user_errors
def run_command(
    maneuver: Annotated[str | None, typer.Argument(help="Manoeuvre name (see --list).")] = None,
    vehicle: Annotated[str, typer.Option(help="Vehicle file (YAML) or bundled name.")] = "sedan",
    model: Annotated[VehicleModel | None, typer.Option(help="Vehicle model (default: the manoeuvre's).")] = None,
    speed: Annotated[float | None, typer.Option(help="Test speed (default: the manoeuvre's).")] = None,
    units: Annotated[SpeedUnit, typer.Option(help="Unit of --speed.")] = SpeedUnit.kph,
    settings: Annotated[list[str] | None, typer.Option("--set", help="Manoeuvre option name=value (repeat).")] = None,
    out: Annotated[Path | None, typer.Option(help="Write time histories, metrics.json, plots, report.html.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print metrics.json to stdout.")] = False,
    list_all: Annotated[bool, typer.Option("--list", help="List the manoeuvres and their options.")] = False,
):
    """Run a standard test (ISO, NHTSA, FMVSS, heavy-vehicle) and report its metrics.

    With --out also the time histories (Parquet, CSV), metrics.json, PNG plots and an HTML report; --json
    prints metrics.json; --list shows the tests and their options."""
    from vdyn import maneuvers

    if list_all or maneuver is None:
        for item in maneuvers.MANEUVERS.values():
            console.print(f"[bold]{item.name}[/]  {item.title} ({item.standard}); model {item.default_model}"
                          + (f", speed {item.default_speed / KPH:g} km/h" if item.uses_speed else ""))  # fmt: skip
            for option in item.options:
                heavy = f" (heavy vehicles: {option.heavy_default:g})" if option.heavy_default is not None else ""
                console.print(f"    {option.name} = {option.default} {option.unit}: {option.help}{heavy}",
                              highlight=False)  # fmt: skip
        return
    speed_mps = None if speed is None else parse_speeds(str(speed), units)[0]
    result = _run_maneuver(maneuver, vehicle, _model_name(model), speed_mps, _parse_settings(settings))
    if out is not None:
        _write_outputs(result, out)
    if as_json:
        print(result.to_json())
        return
    console.print(_metrics_table(result))
    for note in result.notes:
        console.print(f"[dim]note: {escape(note)}[/]")
    if out is not None:
        console.print(f"wrote metrics.json, time histories, plots and report.html to {out}")


#: The standard set of ``vdyn suite``: (manoeuvre, runs at each suite speed, options).
SUITE = (("constant-radius", False, {}), ("step-steer", True, {}), ("swept-sine", False, {}),
         ("lane-change-3888-1", False, {}), ("sine-with-dwell", False, {}))  # fmt: skip
#: Figures of the suite's overview table.
SUITE_OVERVIEW = (
    "static_rollover_threshold_g",
    "rearward_amplification",
    "high_speed_transient_offtracking",
    "low_speed_offtracking",
    "swept_path_width",
    "yaw_damping_ratio",
    "jackknife",
    "onset_time_10deg",
    "understeer_gradient_deg_per_g",
    "roll_gradient_deg_per_g",
    "max_lateral_acceleration",
    "yaw_rate_natural_frequency",
    "yaw_rate_phase_lag_1hz_deg",
    "pass",
    "steering_amplitude_A_deg",
)
#: Columns of the suite's table across speeds: (step-steer key, heading, scale).
SUITE_COLUMNS = (
    ("yaw_rate_gain", "yaw-rate gain [1/s]", 1.0),
    ("lateral_acceleration_gain", "a_y gain [m/s^2/rad]", 1.0),
    ("yaw_rate_response_time", "yaw-rate response time [s]", 1.0),
    ("yaw_rate_peak_response_time", "yaw-rate peak time [s]", 1.0),
    ("yaw_rate_overshoot", "yaw-rate overshoot [%]", 100.0),
    ("lateral_acceleration_response_time", "a_y response time [s]", 1.0),
    ("sideslip_gain", "side-slip gain [-]", 1.0),
    ("roll_gain", "roll gain [-]", 1.0),
)


#: The set of ``vdyn suite`` for combinations (the step steer takes the heavy-vehicle level of ISO 14793).
HEAVY_SUITE = (
    ("static-rollover-threshold", False, {}), ("tilt-table", False, {}), ("rearward-amplification", False, {}),
    ("low-speed-offtracking", False, {}), ("yaw-damping", False, {}), ("jackknife-braking", False, {}),
    ("step-steer", True, {}),
)  # fmt: skip
#: Pass/fail limits for combinations: (manoeuvre, metric, "max" or "min", default). Defaults: NTC, Performance
#: Based Standards Scheme - The Standards and Vehicle Assessment Rules (2008), level 1 (general access).
HEAVY_LIMITS = {
    "static_rollover_threshold_g": ("static-rollover-threshold", "min", 0.35),
    "high_speed_transient_offtracking": ("rearward-amplification", "max", 0.6),
    "swept_path_width": ("low-speed-offtracking", "max", 7.4),
    "yaw_damping_ratio": ("yaw-damping", "min", 0.15),
}


def _verdicts(results, limits):
    """``{"<metric> <= limit": pass}`` of the heavy-vehicle results against the limits (defaults overridden)."""
    unknown = set(limits) - set(HEAVY_LIMITS)
    if unknown:
        raise VdynError(f"--limit: unknown {', '.join(sorted(unknown))}; limits: {', '.join(HEAVY_LIMITS)}")
    verdicts = {}
    for metric, (maneuver, sense, default) in HEAVY_LIMITS.items():
        limit = float(limits.get(metric, default))
        for r in results:
            value = r.metrics.get(metric) if r.maneuver == maneuver else None
            if value is not None:
                ok = value <= limit if sense == "max" else value >= limit
                verdicts[f"{metric} {'<=' if sense == 'max' else '>='} {limit:g}"] = ok
    return verdicts


@app.command("suite")
@user_errors
def suite_command(
    vehicle: VehicleArg,
    model: Annotated[
        VehicleModel | None, typer.Option(help="Vehicle model (default: two-track when the file has roll data).")
    ] = None,
    speed: Annotated[str, typer.Option(help="Step-steer speeds, comma separated.")] = "60,80,100",
    units: Annotated[SpeedUnit, typer.Option(help="Unit of --speed.")] = SpeedUnit.kph,
    out: Annotated[Path | None, typer.Option(help="Report directory (default suite_<vehicle>).")] = None,
    limits: Annotated[
        list[str] | None, typer.Option("--limit", help="Combinations: a pass/fail limit name=value (repeat).")
    ] = None,
):
    """The standard set of tests in one HTML report, with a metrics table across speeds.

    A single unit: steady-state circle, step steer at each speed, frequency response, ISO 3888-1 lane change,
    sine with dwell. A combination: static rollover threshold, rearward amplification and transient
    offtracking, low-speed offtracking and swept path, yaw damping, jackknife under braking, step steer, with
    pass/fail against limits (default: the NTC performance-based standards, level 1; --limit to change)."""
    from vdyn import maneuvers
    from vdyn.params import load_vehicle
    from vdyn.plots.maneuvers import write_figures
    from vdyn.report.html import metrics_table, write_report
    from vdyn.sim.assembly import has_roll_data

    car = load_vehicle(vehicle)
    out = out or Path(f"suite_{Path(vehicle).stem}")
    speeds = parse_speeds(speed, units)
    suite = HEAVY_SUITE if car.is_combination else SUITE
    plan = [(name, s, options) for name, per_speed, options in suite for s in (speeds if per_speed else [None])]
    model_name = _model_name(model) or (
        "two_track" if has_roll_data(car) and not car.is_combination else "single_track"
    )
    results, failures = [], []
    bar, update = _progress(f"suite on {car.name}")
    with bar:
        for index, (name, s, options) in enumerate(plan):
            update(index, len(plan))
            try:
                results.append(maneuvers.run(name, car, model=model_name, speed=s, **options))
            except VdynError as exc:  # one failing test keeps the others
                failures.append(f"{name}: {exc}")
        update(len(plan), len(plan))
    rows = {}
    for r in results:
        if r.maneuver == "step-steer":
            values = {key: r.metrics.get(key) for key, _, _ in SUITE_COLUMNS}
            rows[f"{r.options['speed'] / KPH:g} km/h"] = {
                heading: None if values[key] is None else values[key] * scale for key, heading, scale in SUITE_COLUMNS
            }
    overview = {f"{r.maneuver}: {key}": r.metrics[key] for r in results for key in SUITE_OVERVIEW if key in r.metrics}
    if car.is_combination:
        overview |= _verdicts(results, _parse_settings(limits))
    summary = "<h2>Summary</h2>" + metrics_table(overview) + metrics_table(rows, [c[1] for c in SUITE_COLUMNS])
    summary += "".join(f'<p class="fail">{escape(f)}</p>' for f in failures)
    out.mkdir(parents=True, exist_ok=True)
    sections = []
    for r in results:
        folder = out / (r.maneuver + (f"_{r.options['speed'] / KPH:g}kph" if r.maneuver == "step-steer" else ""))
        folder.mkdir(exist_ok=True)
        r.write(folder)
        sections.append((r, write_figures(r, folder)))
    write_report(out / "report.html", f"Handling suite: {car.name}", sections, summary)
    (out / "metrics.json").write_text("[" + ",\n".join(r.to_json() for r in results) + "]")
    shown = "articulated" if car.is_combination else model_name
    table = Table(title=f"{car.name}: handling suite ({shown})", box=None)
    table.add_column("metric")
    table.add_column("value", justify="right")
    for key, value in overview.items():
        table.add_row(key, f"{value:.4g}" if isinstance(value, float) else str(value))
    console.print(table)
    speeds_table = Table(title="step steer across speeds", box=None)
    speeds_table.add_column("speed")
    for _, heading, _ in SUITE_COLUMNS:
        speeds_table.add_column(heading, justify="right")
    for label, row in rows.items():
        speeds_table.add_row(label, *(_fmt(v, 1.0, 4) for v in row.values()))
    console.print(speeds_table)
    for failure in failures:
        error_console.print(f"[yellow]not run:[/] {escape(failure)}")
    console.print(f"wrote {out / 'report.html'} and metrics.json")


tire_app = typer.Typer(
    help="Magic Formula tires from .tir property files: coefficients, curves, point evaluation.",
    no_args_is_help=True,
)
app.add_typer(tire_app, name="tire")
TireFileArg = Annotated[
    Path, typer.Argument(help="Tire property file (.tir, TNO/ADAMS FILE_VERSION 3) or bundled tire.")
]


def _load_tire(path):
    """Load a tire, turning the missing-coefficient warning into a note on stderr."""
    import warnings

    from vdyn.tires import MissingCoefficientsWarning, load

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", MissingCoefficientsWarning)
        tire = load(path)
    for warning in caught:
        error_console.print(f"[yellow]note:[/] {escape(str(warning.message))}", highlight=False)
    return tire


@tire_app.command("info")
@user_errors
def tire_info(file: TireFileArg):
    """Model version, dimensions, stiffness and friction at nominal load, and the coefficient check."""
    from vdyn.tires import check_coefficients

    tire = _load_tire(file)
    p = tire.parameters
    fz0 = p["FNOMIN"]
    out = tire.evaluate(fz0, 0.0, 0.0)
    table = Table(show_header=False, box=None)
    table.add_row("file", str(file))
    table.add_row("model", f"Magic Formula {tire.version / 10:.1f} (FITTYP {tire.fittyp}), measured {tire.tyre_side}")
    table.add_row(
        "dimensions",
        f"R0 {p['UNLOADED_RADIUS']:.4g} m, width {p['WIDTH']:.4g} m, aspect ratio {p['ASPECT_RATIO']:.3g}, "
        f"rim radius {p['RIM_RADIUS']:.4g} m",
    )
    table.add_row("nominal load FNOMIN", f"{fz0:.5g} N")
    table.add_row("pressure", f"{p['INFLPRES'] / 1e5:.4g} bar (nominal {p['NOMPRES'] / 1e5:.4g} bar)")
    table.add_row("reference speed LONGVL", f"{p['LONGVL']:.4g} m/s")
    stiffness = tire.cornering_stiffness(fz0)
    table.add_row(
        "cornering stiffness",
        f"{stiffness:.6g} N/rad = {stiffness * DEG:.5g} N/deg at zero slip "
        f"(Kya = {float(out.cornering_stiffness):.6g} N/rad, ISO-W)",
    )
    table.add_row("slip stiffness Kxk", f"{float(out.slip_stiffness):.6g} N")
    table.add_row("peak friction", f"mu_x {float(out.mu_x):.4g}, mu_y {float(out.mu_y):.4g}")
    table.add_row(
        "loaded radius",
        f"{float(out.loaded_radius):.4g} m, effective rolling radius {float(out.effective_radius):.4g} m",
    )
    table.add_row(
        "relaxation lengths",
        f"{float(out.relaxation_length_x):.4g} m (long.), {float(out.relaxation_length_y):.4g} m (lat.)",
    )
    console.print(table)
    findings = check_coefficients(tire)
    if findings:
        console.print(f"[bold yellow]coefficient check: {len(findings)} finding(s)[/]")
        for finding in findings:
            console.print(f"  - {escape(str(finding))}", highlight=False)
    else:
        console.print("[green]coefficient check: no findings[/]")


@tire_app.command("plot")
@user_errors
def tire_plot(
    file: TireFileArg,
    fz: Annotated[str | None, typer.Option(help="Comma-separated loads [N]; default 0.5, 1, 1.5 x FNOMIN.")] = None,
    out: Annotated[Path, typer.Option(help="Directory for the PNGs.")] = Path("tire_plots"),
):
    """PNGs: Fy-alpha, Fx-kappa and Mz-alpha at several loads, combined-slip envelopes, Mz-Fy."""
    from vdyn.plots.tires import write_tire_plots

    tire = _load_tire(file)
    fz0 = tire.parameters["FNOMIN"]
    loads = parse_numbers(fz, "--fz") if fz else [0.5 * fz0, fz0, 1.5 * fz0]
    paths = write_tire_plots(tire, loads, out, label=file.stem)
    console.print(f"wrote {len(paths)} plots to {out}: " + ", ".join(path.name for path in paths))


@tire_app.command("eval")
@user_errors
def tire_eval(
    file: TireFileArg,
    fz: Annotated[str, typer.Option(help="Vertical load(s) [N], comma-separated.")],
    kappa: Annotated[str, typer.Option(help="Longitudinal slip(s) [-].")] = "0",
    alpha: Annotated[str, typer.Option(help="Slip angle(s), ISO-W [rad, or deg with --deg].")] = "0",
    gamma: Annotated[str, typer.Option(help="Inclination angle(s) [rad, or deg with --deg].")] = "0",
    vx: Annotated[float | None, typer.Option(help="Forward speed [m/s]; default LONGVL.")] = None,
    deg: Annotated[bool, typer.Option("--deg", help="Angles given in degrees.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON (SI units).")] = False,
):
    """Evaluate forces and moments at given operating points (lists broadcast against each other)."""
    import numpy as np

    tire = _load_tire(file)
    scale = DEG if deg else 1.0
    try:
        inputs = np.broadcast_arrays(
            np.array(parse_numbers(fz, "--fz")),
            np.array(parse_numbers(kappa, "--kappa")),
            np.array(parse_numbers(alpha, "--alpha")) * scale,
            np.array(parse_numbers(gamma, "--gamma")) * scale,
        )
    except ValueError:
        from vdyn.errors import ParameterError

        raise ParameterError("--fz, --kappa, --alpha, --gamma: lists must have equal lengths or length 1") from None
    result = tire.evaluate(*inputs, vx=vx)
    if as_json:
        data = {
            "inputs": {
                name: values.tolist() for name, values in zip(("fz", "kappa", "alpha", "gamma"), inputs, strict=True)
            }
        }
        print(json.dumps(data | result.to_dict(), indent=2))
        return
    table = Table(title=f"{file.name} (ISO-W axes)")
    for column in (
        "Fz [N]",
        "kappa",
        "alpha [deg]",
        "gamma [deg]",
        "Fx [N]",
        "Fy [N]",
        "Mz [N m]",
        "Mx [N m]",
        "My [N m]",
    ):
        table.add_column(column, justify="right")
    for k in range(inputs[0].size):
        table.add_row(
            f"{inputs[0][k]:.6g}",
            f"{inputs[1][k]:.4g}",
            f"{inputs[2][k] / DEG:.4g}",
            f"{inputs[3][k] / DEG:.4g}",
            *(f"{getattr(result, name)[k]:.6g}" for name in ("fx", "fy", "mz", "mx", "my")),
        )
    console.print(table)
    if result.clipped:
        console.print(f"[yellow]note:[/] clipped to the file's ranges: {result.clipped}")


def main():  # pragma: no cover - console entry point alias
    app()
