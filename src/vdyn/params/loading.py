"""Loading vehicle files: YAML (``safe_load``, duplicate keys rejected) validated by :mod:`vdyn.params.schema`."""

import difflib
import typing
from importlib import resources
from pathlib import Path

import yaml
from pydantic import BaseModel, ValidationError

from vdyn.errors import ParameterError
from vdyn.params.schema import Vehicle

#: Unit of each schema field, for error messages.
FIELD_UNITS = {
    "mass": "kg",
    "yaw_inertia": "kg m^2",
    "x": "m",
    "x_leading": "m",
    "x_trailing": "m",
    "cornering_stiffness": "N/rad",
    "aligning_stiffness": "N m/rad",
    "wheel_radius": "m",
    "drag_area": "m^2",
    "lift_area": "m^2",
    "air_density": "kg/m^3",
    "wheel_inertia": "kg m^2",
    "steer": "rad per unit steer input",
    "track": "m",
    "cg_height": "m",
}


class _UniqueKeyLoader(yaml.SafeLoader):
    """SafeLoader that rejects a mapping key given twice (YAML would silently keep the last)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def bundled_vehicles() -> dict[str, Path]:
    """Names and paths of the example vehicles shipped with vdyn."""
    library = resources.files("vdyn.params") / "library"
    return {Path(entry.name).stem: Path(str(entry)) for entry in library.iterdir() if entry.name.endswith(".yaml")}


def read_yaml(path: Path):
    """Read a YAML file with ``safe_load`` semantics; errors name the file and line."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ParameterError(f"{path}: cannot read file ({exc.strerror or exc})") from None
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown position"
        raise ParameterError(f"{path}: invalid YAML at {where}: {exc.problem or exc.context}") from None
    except yaml.YAMLError as exc:
        raise ParameterError(f"{path}: invalid YAML: {exc}") from None


def resolve_vehicle_path(path_or_name) -> Path:
    """Path of a vehicle file given its path or the name of a bundled example."""
    path = Path(path_or_name)
    if path.suffix in (".yaml", ".yml") or path.exists():
        if not path.is_file():
            raise ParameterError(f"{path}: no such vehicle file")
        return path
    library = bundled_vehicles()
    if str(path_or_name) in library:
        return library[str(path_or_name)]
    close = difflib.get_close_matches(str(path_or_name), library, n=3)
    hint = f"; did you mean {', '.join(close)}?" if close else ""
    raise ParameterError(
        f"'{path_or_name}' is neither a vehicle file nor a bundled vehicle ({', '.join(sorted(library))}){hint}"
    )


def load_vehicle(path_or_name) -> Vehicle:
    """Load and validate a vehicle.

    Parameters
    ----------
    path_or_name : str or path-like
        A YAML vehicle file, or the name of a bundled example (see ``vdyn vehicles``).

    Returns
    -------
    Vehicle
        The validated vehicle.

    Raises
    ------
    ParameterError
        The file is missing or not valid YAML, or a value is missing, unknown or out of range; the message names
        the file, the field path, the value and what is allowed.
    """
    path = resolve_vehicle_path(path_or_name)
    data = read_yaml(path)
    resolve_tire_files(data, path.parent, str(path))
    return vehicle_from_dict(data, source=str(path))


def resolve_tire_files(data, base: Path, source: str) -> None:
    """Make every axle's ``tire.file`` absolute (relative to ``base``) and check that it exists."""
    units = data.get("units") if isinstance(data, dict) else None
    for j, unit in enumerate(units if isinstance(units, list) else []):
        axles = unit.get("axles") if isinstance(unit, dict) else None
        for i, axle in enumerate(axles if isinstance(axles, list) else []):
            tire = axle.get("tire") if isinstance(axle, dict) else None
            if isinstance(tire, dict) and isinstance(tire.get("file"), str):
                file = (base / tire["file"]).resolve()
                if not file.is_file():
                    raise ParameterError(f"{source}: units[{j}].axles[{i}].tire.file = {tire['file']!r}: no such file")
                tire["file"] = str(file)


def vehicle_from_dict(data, source: str = "vehicle") -> Vehicle:
    """Validate a vehicle given as plain data (the parsed YAML); see :func:`load_vehicle`."""
    if not isinstance(data, dict):
        raise ParameterError(f"{source}: a vehicle file must be a mapping with keys name, units, hitches")
    try:
        return Vehicle.model_validate(data)
    except ValidationError as exc:
        lines = [format_validation_error(error) for error in exc.errors()]
        raise ParameterError(f"{source}: invalid vehicle\n" + "\n".join(f"  - {line}" for line in lines)) from None


def format_validation_error(error: dict) -> str:
    """One readable line for one pydantic error: field path, value, what is allowed."""
    loc = error["loc"]
    path = field_path(loc)
    message = error["msg"].removeprefix("Value error, ")
    if error["type"] == "extra_forbidden":
        allowed = allowed_keys(loc[:-1])
        close = difflib.get_close_matches(str(loc[-1]), allowed, n=3)
        hint = f"did you mean {', '.join(close)}? " if close else ""
        return f"{path}: unknown key; {hint}allowed keys: {', '.join(allowed)}"
    if error["type"] == "missing":
        return f"{path}: required key is missing"
    if not loc:
        return message
    unit = FIELD_UNITS.get(str(loc[-1]))
    unit_text = f" [{unit}]" if unit else ""
    return f"{path} = {error['input']!r}: {message}{unit_text}"


def field_path(loc) -> str:
    """``('units', 0, 'mass')`` -> ``units[0].mass``."""
    text = ""
    for part in loc:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text or "(vehicle)"


def allowed_keys(loc) -> list[str]:
    """Field names of the schema model found at ``loc`` (a path into :class:`Vehicle`)."""
    from vdyn.params.tires import SPECS, MagicFormulaSpec

    model: type[BaseModel] = Vehicle
    for part in loc:
        if isinstance(part, int):
            continue
        if part not in model.model_fields:  # the tag of a tagged union (tire model)
            model = SPECS.get(part, MagicFormulaSpec)
            continue
        annotation = model.model_fields[part].annotation
        model = next(arg for arg in _flatten(annotation) if isinstance(arg, type) and issubclass(arg, BaseModel))
    return list(model.model_fields)


def _flatten(annotation):
    yield annotation
    for arg in typing.get_args(annotation):
        yield from _flatten(arg)
