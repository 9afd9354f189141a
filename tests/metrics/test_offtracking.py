"""No-slip kinematics of articulated vehicles (vdyn.metrics.offtracking) against the steady turn's geometry."""

import math

import numpy as np
import pytest

from vdyn.metrics.offtracking import kinematic_poses, no_slip_point, towing_geometry
from vdyn.params import load_vehicle


@pytest.mark.parametrize("name", ["tractor_semitrailer", "a_double", "rigid_truck_6x4"])
def test_a_long_circle_settles_at_the_steady_offtracking(name):
    vehicle = load_vehicle(name)
    radius = 15.0  # of the steer axle's centre
    turns = np.linspace(0.0, 6 * math.pi, 60000)  # three laps, 4.7 mm apart
    front_x, front_y = radius * np.sin(turns), radius * (1 - np.cos(turns))
    poses = kinematic_poses(vehicle, front_x, front_y, 0.0)
    # steady turn: each no-slip point circles the centre; a point a distance d ahead of it lies at
    # sqrt(R^2 + d^2): R_k^2 = R_lead^2 - rod_k^2, then the next leading point at sqrt(R_k^2 + offset_k^2)
    rods, offsets = towing_geometry(vehicle)
    squared = radius**2
    for rod, offset in zip(rods, offsets, strict=True):
        rear = squared - rod**2
        squared = rear + offset**2
    x, y, yaw = poses[-1]
    back = no_slip_point(vehicle.units[-1])
    rear_x, rear_y = x[-1] + back * math.cos(yaw[-1]), y[-1] + back * math.sin(yaw[-1])
    assert math.hypot(rear_x, rear_y - radius) == pytest.approx(math.sqrt(rear), rel=1e-3)
    # every unit heads along its circle: perpendicular to the radius through its no-slip point
    for pose, unit in zip(poses, vehicle.units, strict=True):
        x, y, yaw = (values[-1] for values in pose)
        back = no_slip_point(unit)
        px, py = x + back * math.cos(yaw), y + back * math.sin(yaw)
        radial = np.array([px, py - radius]) / math.hypot(px, py - radius)
        assert abs(radial @ np.array([math.cos(yaw), math.sin(yaw)])) < 2e-3


def test_a_straight_path_keeps_the_units_in_line():
    vehicle = load_vehicle("a_double")
    front = np.linspace(0.0, 50.0, 5001)
    cg = 50.0 - max(axle.x for axle in vehicle.units[0].axles)  # the lead unit's CG behind its front axle
    for k, (x, y, yaw) in enumerate(kinematic_poses(vehicle, front, np.zeros_like(front), 0.0)):
        assert np.all(np.abs(y) < 1e-12) and np.all(np.abs(yaw) < 1e-12)
        assert x[-1] == pytest.approx(cg, abs=1e-9)  # each CG its hitch distances behind the one ahead
        if k < len(vehicle.hitches):
            cg += vehicle.hitches[k].x_leading - vehicle.hitches[k].x_trailing
