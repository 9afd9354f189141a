"""Tires in vehicle files: specs validate, files resolve, axle cornering stiffness comes from the tire."""

import copy
import warnings

import pytest
import yaml

from vdyn.errors import ParameterError
from vdyn.linear import steady_state_handling
from vdyn.params import load_vehicle, vehicle_from_dict
from vdyn.params.static import static_loads
from vdyn.tires import Fiala, load, with_tire_stiffness
from vdyn.units import G

from ..conftest import SEDAN
from .conftest import REFERENCE


def sedan_with(tire, rear_tire=None, **axle):
    data = copy.deepcopy(SEDAN)
    for index, spec in enumerate((tire, rear_tire or tire)):
        entry = data["units"][0]["axles"][index]
        del entry["cornering_stiffness"]
        entry["tire"] = spec
        entry.update(axle)
    return data


def test_axle_stiffness_from_an_analytical_tire():
    spec = {"model": "fiala", "cornering_stiffness": 60000.0, "slip_stiffness": 90000.0, "mu": 1.0}
    vehicle = with_tire_stiffness(vehicle_from_dict(sedan_with(spec)))
    assert [axle.cornering_stiffness for axle in vehicle.units[0].axles] == pytest.approx([120000.0, 120000.0])


def test_dual_tires_double_the_count():
    spec = {"model": "linear", "cornering_stiffness": 50000.0, "slip_stiffness": 90000.0}
    vehicle = with_tire_stiffness(vehicle_from_dict(sedan_with(spec, tires_per_side=2)))
    assert vehicle.units[0].axles[0].cornering_stiffness == pytest.approx(4 * 50000.0)


def test_magic_formula_tire_at_the_static_load(tmp_path):
    source = REFERENCE / "PacejkaBook_Defaults.tir"
    (tmp_path / "car.tir").write_text(source.read_text())
    path = tmp_path / "car.yaml"
    path.write_text(yaml.safe_dump(sedan_with({"file": "car.tir"})))
    vehicle = load_vehicle(path)
    loads = static_loads(vehicle).axles[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tire = load(source)
    resolved = with_tire_stiffness(vehicle)
    for axle, axle_load in zip(resolved.units[0].axles, loads, strict=True):
        assert axle.cornering_stiffness == pytest.approx(2 * tire.cornering_stiffness(axle_load / 2), rel=1e-9)
    for axle, axle_load in zip(resolved.units[0].axles, loads, strict=True):
        assert axle.aligning_stiffness == pytest.approx(2 * tire.aligning_stiffness(axle_load / 2), rel=1e-9)
        assert axle.aligning_stiffness > 0
    handling = steady_state_handling(vehicle)  # the linear layer resolves the tires itself
    (cf, cmf), (cr, cmr) = ((axle.cornering_stiffness, axle.aligning_stiffness) for axle in resolved.units[0].axles)
    a, b = 1.1, 1.6
    # hand derivation with tire moments -C_M alpha: K = m [(b Cr + CMr) - (a Cf - CMf)] / (Cf Cr L + Cf CMr - Cr CMf)
    expected = 1500 * ((b * cr + cmr) - (a * cf - cmf)) / (cf * cr * (a + b) + cf * cmr - cr * cmf)
    assert handling.understeer_gradient == pytest.approx(expected, rel=1e-9)
    # the aligning moments add understeer
    assert handling.understeer_gradient > 1500 / 2.7 * (b / cf - a / cr)


def test_bundled_sedan_on_mf_tires():
    vehicle = load_vehicle("sedan_mf")
    resolved = with_tire_stiffness(vehicle)
    front = resolved.units[0].axles[0]
    assert 5e4 < front.cornering_stiffness < 3e5
    loads = static_loads(vehicle).axles[0]
    assert loads[0] == pytest.approx(1500 * G * 1.6 / 2.7)


def test_missing_tire_file_fails_at_load_time(tmp_path):
    path = tmp_path / "car.yaml"
    path.write_text(yaml.safe_dump(sedan_with({"file": "nowhere.tir"})))
    with pytest.raises(ParameterError, match=r"units\[0\].axles\[0\].tire.file = 'nowhere.tir': no such file"):
        load_vehicle(path)


def test_tire_specs_are_validated():
    bad = {"model": "fiala", "cornering_stiffness": -5.0, "slip_stiffness": 1.0, "mu": 1.0}
    with pytest.raises(ParameterError, match="cornering_stiffness = -5.0"):
        vehicle_from_dict(sedan_with(bad))
    typo = {"model": "fiala", "cornering_stiffness": 5.0, "slip_stiffness": 1.0, "mu": 1.0, "muu": 2}
    with pytest.raises(ParameterError, match="muu: unknown key; did you mean mu"):
        vehicle_from_dict(sedan_with(typo))
    data = copy.deepcopy(SEDAN)
    del data["units"][0]["axles"][0]["cornering_stiffness"]
    with pytest.raises(ParameterError, match="give cornering_stiffness"):
        vehicle_from_dict(data)


def test_indeterminate_load_needs_static_load():
    spec = {"model": "linear", "cornering_stiffness": 50000.0, "slip_stiffness": 90000.0}
    data = sedan_with(spec)
    data["units"][0]["axles"].append({"x": -4.0, "tire": spec})
    with pytest.raises(ParameterError, match="static_load"):
        with_tire_stiffness(vehicle_from_dict(data))
    for axle, load_n in zip(data["units"][0]["axles"], (6000.0, 5000.0, 3700.0), strict=True):
        axle["static_load"] = load_n
    vehicle = with_tire_stiffness(vehicle_from_dict(data))
    assert vehicle.units[0].axles[2].cornering_stiffness == pytest.approx(100000.0)


def test_analytical_tire_class_agrees_with_spec():
    assert Fiala(cornering_stiffness=1e5, slip_stiffness=2e5, mu=1.0).cornering_stiffness(3000.0) == pytest.approx(1e5)
