"""Vehicle parameters: schemas, loading, bundled examples and derived static quantities."""

from vdyn.params.loading import bundled_vehicles, load_vehicle, vehicle_from_dict
from vdyn.params.schema import Axle, Hitch, Unit, Vehicle

__all__ = ["Axle", "Hitch", "Unit", "Vehicle", "bundled_vehicles", "load_vehicle", "vehicle_from_dict"]
