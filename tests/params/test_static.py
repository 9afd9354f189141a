"""Static axle loads by the lever rule, checked by hand and by equilibrium."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vdyn.params import load_vehicle, vehicle_from_dict
from vdyn.params.static import axle_groups, static_loads, wheelbase
from vdyn.units import G

from ..conftest import car_trailer, two_axle_car


def test_two_axle_car_by_lever_rule():
    loads = static_loads(load_vehicle("sedan"))
    front, rear = loads.axles[0]
    assert front == pytest.approx(1500 * G * 1.6 / 2.7, rel=1e-12)
    assert rear == pytest.approx(1500 * G * 1.1 / 2.7, rel=1e-12)
    assert wheelbase(load_vehicle("sedan").units[0]) == pytest.approx(2.7)


def test_tandem_shares_equally():
    truck = load_vehicle("rigid_truck_6x4")
    assert axle_groups(truck.units[0]) == [[0], [1, 2]]
    loads = static_loads(truck).axles[0]
    assert loads[1] == pytest.approx(loads[2])
    centre = (-1.35 - 2.65) / 2
    assert loads[0] == pytest.approx(26000 * G * (0.0 - centre) / (3.8 - centre))


def test_kingpin_load_of_the_semitrailer():
    truck = load_vehicle("tractor_semitrailer")
    loads = static_loads(truck)
    # Semitrailer: kingpin at +5.2, tridem centre at -2.5: kingpin carries 30 t * 2.5/7.7.
    assert loads.hitches[0] == pytest.approx(30000 * G * 2.5 / 7.7)
    # Tractor: front axle at +1.3, tandem centre -2.8, own weight at 0 and the kingpin load at -2.5.
    kingpin = loads.hitches[0]
    front = (7500 * G * 2.8 + kingpin * (-2.5 + 2.8)) / 4.1
    assert loads.axles[0][0] == pytest.approx(front)


def test_indeterminate_supports_give_none():
    data = two_axle_car()
    data["units"][0]["axles"].append({"x": -4.0, "cornering_stiffness": 1e5})  # three separate supports
    assert static_loads(vehicle_from_dict(data)).axles[0] == [None, None, None]


@settings(max_examples=50, deadline=None)
@given(
    st.floats(500, 3000),
    st.floats(-1.0, 2.0),
    st.floats(1.0, 5.0),
)
def test_loads_balance_the_total_weight(trailer_mass, axle_x, hitch_to_cg):
    vehicle = vehicle_from_dict(car_trailer(trailer_mass=trailer_mass, axle_x=axle_x - 1.5, hitch_to_cg=hitch_to_cg))
    loads = static_loads(vehicle)
    total = sum(load for unit in loads.axles for load in unit)
    assert total == pytest.approx((1500 + trailer_mass) * G, rel=1e-9)
