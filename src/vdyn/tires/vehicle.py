"""Tires of a vehicle file: building them from their specifications and deriving axle cornering stiffness."""

from functools import lru_cache

from vdyn.errors import ParameterError
from vdyn.params.schema import Vehicle
from vdyn.params.static import static_loads
from vdyn.params.tires import MagicFormulaSpec
from vdyn.tires.base import TireModel
from vdyn.tires.magic_formula import load
from vdyn.tires.models import AnalyticalTire


@lru_cache(maxsize=64)
def _load_cached(path: str, side):
    return load(path, side)


def build_tire(spec) -> TireModel:
    """The tire model of a specification from a vehicle file (Magic Formula files are read once)."""
    if isinstance(spec, MagicFormulaSpec):
        return _load_cached(spec.file, spec.side.upper() if spec.side else None)
    return AnalyticalTire.from_spec(spec)


def with_tire_stiffness(vehicle: Vehicle) -> Vehicle:
    """The vehicle with every axle's missing ``cornering_stiffness`` taken from its tire at the static load.

    The axle stiffness is the number of tires times one tire's stiffness at the axle load shared equally; a
    missing ``aligning_stiffness`` is taken from the tire the same way.

    Raises
    ------
    ParameterError
        An axle without stiffness has no static load (statically indeterminate, no ``static_load`` given).
    """
    if all(
        axle.cornering_stiffness is not None and (axle.tire is None or axle.aligning_stiffness is not None)
        for unit in vehicle.units
        for axle in unit.axles
    ):
        return vehicle
    loads = static_loads(vehicle)
    units = []
    for j, unit in enumerate(vehicle.units):
        axles = []
        for i, axle in enumerate(unit.axles):
            if axle.tire is not None and (axle.cornering_stiffness is None or axle.aligning_stiffness is None):
                load = axle.static_load or loads.axles[j][i]
                if load is None:
                    raise ParameterError(
                        f"units[{j}].axles[{i}]: the static axle load is indeterminate; give static_load [N] "
                        "or cornering_stiffness [N/rad]"
                    )
                lateral, aligning = build_tire(axle.tire).zero_slip_stiffness(load / axle.tire_count)
                update = {}
                if axle.cornering_stiffness is None:
                    update["cornering_stiffness"] = float(axle.tire_count * lateral)
                if axle.aligning_stiffness is None:
                    update["aligning_stiffness"] = float(axle.tire_count * aligning)
                axle = axle.model_copy(update=update)
            axles.append(axle)
        units.append(unit.model_copy(update={"axles": axles}))
    return vehicle.model_copy(update={"units": units})
