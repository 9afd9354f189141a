"""Aerodynamic drag and lift in the single-track model, against the closed-form coast-down."""

import copy

import numpy as np
import pytest

import vdyn
from vdyn.errors import ParameterError
from vdyn.params import vehicle_from_dict
from vdyn.units import G

from ..conftest import SEDAN


def sedan_with_aero(**aero):
    data = copy.deepcopy(SEDAN)
    data["units"][0]["aero"] = aero
    return vehicle_from_dict(data)


def test_coast_down_follows_the_quadratic_drag_law():
    vehicle = sedan_with_aero(drag_area=0.7, air_density=1.2)
    result = vdyn.simulate(vehicle, speed=30.0, duration=20.0, dt=1e-2, hold_speed=False)
    k = 0.5 * 1.2 * 0.7 / 1500.0  # dv/dt = -k v^2  ->  v = v0 / (1 + k v0 t)
    np.testing.assert_allclose(result["vx"], 30.0 / (1 + k * 30.0 * result.time), rtol=1e-9)


def test_lift_unloads_the_axles_and_the_holder_pays_for_drag():
    vehicle = sedan_with_aero(drag_area=0.7, lift_area=0.3)
    result = vdyn.simulate(vehicle, speed=40.0, duration=1.0)
    total = result["fz_1"][-1] + result["fz_2"][-1]
    assert total == pytest.approx(1500 * G - 0.5 * 1.204 * 0.3 * 40.0**2, rel=1e-9)
    assert result["fz_1"][-1] / total == pytest.approx(1.6 / 2.7, rel=1e-9)
    assert result["vx"][-1] == pytest.approx(40.0, rel=1e-12)


def test_aero_keys_are_validated():
    with pytest.raises(ParameterError, match="drag_area = -1.0"):
        sedan_with_aero(drag_area=-1.0)
    with pytest.raises(ParameterError, match="did you mean drag_area"):
        sedan_with_aero(drag_aera=0.6)
