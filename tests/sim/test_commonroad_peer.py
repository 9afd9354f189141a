"""Peer comparison: CommonRoad's single-track model (an independent implementation) in the linear range."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import vdyn
from vdyn.params import vehicle_from_dict

vehiclemodels = pytest.importorskip("vehiclemodels")
from vehiclemodels.parameters_vehicle2 import parameters_vehicle2  # noqa: E402
from vehiclemodels.vehicle_dynamics_st import vehicle_dynamics_st  # noqa: E402

SPEED, AMPLITUDE, FREQUENCY = 20.0, 0.004, 0.8


def commonroad_vehicle(p):
    """The CommonRoad vehicle as a vdyn file: axle stiffness mu C_S Fz_static (their g = 9.81)."""
    mu, c_s = p.tire.p_dy1, -p.tire.p_ky1 / p.tire.p_dy1
    length = p.a + p.b
    front = mu * c_s * p.m * 9.81 * p.b / length
    rear = mu * c_s * p.m * 9.81 * p.a / length
    return vehicle_from_dict(
        {
            "name": "CommonRoad vehicle 2",
            "units": [
                {
                    "name": "car",
                    "mass": p.m,
                    "yaw_inertia": p.I_z,
                    "axles": [
                        {"x": p.a, "cornering_stiffness": front, "steer": 1.0},
                        {"x": -p.b, "cornering_stiffness": rear},
                    ],
                }
            ],
        }
    )


def test_yaw_rate_agrees_with_commonroad_single_track():
    p = parameters_vehicle2()
    omega = 2 * math.pi * FREQUENCY

    def rhs(t, x):
        return vehicle_dynamics_st(x, [AMPLITUDE * omega * math.cos(omega * t), 0.0], p)

    time = np.linspace(0.0, 5.0, 501)
    reference = solve_ivp(rhs, (0.0, time[-1]), [0, 0, 0, SPEED, 0, 0, 0], t_eval=time, rtol=1e-10, atol=1e-12)
    ours = vdyn.simulate(
        commonroad_vehicle(p), speed=SPEED, steer=lambda t: AMPLITUDE * np.sin(omega * t), duration=5.0, dt=0.01
    )
    peak = np.max(np.abs(reference.y[5]))
    assert np.max(np.abs(ours["yaw_rate"] - reference.y[5])) < 0.01 * peak
    assert np.max(np.abs(ours["sideslip"] - reference.y[6])) < 0.01 * np.max(np.abs(reference.y[6]))
