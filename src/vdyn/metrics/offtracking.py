"""Kinematic (no-slip) paths of an articulated vehicle's units: the 'tractrix' each unit's axles draw when the
lead unit's steer axle moves along a path at walking speed, the classic offtracking model (SAE J695; Fancher &
Winkler, *Directional performance issues in evaluation and design of articulated heavy vehicles*, Vehicle
System Dynamics 45, 2007). Each unit turns about its no-slip point, the centre of its unsteered axles (multi-axle
groups act at their centre, the usual approximation of their tire scrub), which moves towards the unit's
leading point (steer axle or front hitch) at a fixed distance."""

import math

import numpy as np
from numba import njit


def no_slip_point(unit) -> float:
    """Position [m] ahead of the unit's CG of its no-slip point: the mean of its unsteered axles (all its axles
    when every one steers)."""
    unsteered = [axle.x for axle in unit.axles if axle.steer == 0.0] or [axle.x for axle in unit.axles]
    return float(np.mean(unsteered))


def towing_geometry(vehicle):
    """``(rods, offsets)`` [m]: per unit the distance from its leading point (the lead unit's foremost axle, else
    its front hitch) back to its no-slip point; per hitch the distance from the leading unit's no-slip point
    back to the hitch (negative when the hitch sits ahead of it)."""
    lead = vehicle.units[0]
    rods = [max(axle.x for axle in lead.axles) - no_slip_point(lead)]
    offsets = []
    for j, hitch in enumerate(vehicle.hitches):
        offsets.append(no_slip_point(vehicle.units[j]) - hitch.x_leading)
        rods.append(hitch.x_trailing - no_slip_point(vehicle.units[j + 1]))
    return np.array(rods, dtype=float), np.array(offsets + [0.0], dtype=float)


@njit(cache=True)
def _pull(front_x, front_y, heading, rods, offsets, poses):
    """Drag the chain along the front path: each no-slip point moves to lie ``rod`` behind its leading point
    along the line joining them; poses (samples x units x 3) of the no-slip points."""
    units = rods.shape[0]
    rear_x, rear_y = np.empty(units), np.empty(units)
    lead_x, lead_y = front_x[0], front_y[0]
    for k in range(units):  # in line at the start
        rear_x[k] = lead_x - rods[k] * math.cos(heading)
        rear_y[k] = lead_y - rods[k] * math.sin(heading)
        lead_x = rear_x[k] - offsets[k] * math.cos(heading)
        lead_y = rear_y[k] - offsets[k] * math.sin(heading)
    for i in range(front_x.shape[0]):
        lead_x, lead_y = front_x[i], front_y[i]
        for k in range(units):
            dx, dy = lead_x - rear_x[k], lead_y - rear_y[k]
            length = math.sqrt(dx * dx + dy * dy)
            rear_x[k], rear_y[k] = lead_x - rods[k] * dx / length, lead_y - rods[k] * dy / length
            poses[i, k, 0], poses[i, k, 1], poses[i, k, 2] = rear_x[k], rear_y[k], math.atan2(dy, dx)
            lead_x, lead_y = rear_x[k] - offsets[k] * dx / length, rear_y[k] - offsets[k] * dy / length


def kinematic_poses(vehicle, front_x, front_y, heading):
    """Each unit's CG position [m] and yaw [rad] over the samples of the lead unit's foremost axle path
    ``(front_x, front_y)`` [m] (closely spaced: the pull is first order in the step), starting in line at
    ``heading`` [rad]; a list of ``(x, y, yaw)`` arrays, one per unit, like a simulation's channels."""
    rods, offsets = towing_geometry(vehicle)
    front_x, front_y = np.ascontiguousarray(front_x, dtype=float), np.ascontiguousarray(front_y, dtype=float)
    poses = np.empty((len(front_x), len(rods), 3))
    _pull(front_x, front_y, float(heading), rods, offsets, poses)
    yaw = np.unwrap(poses[:, :, 2], axis=0)
    result = []
    for k, unit in enumerate(vehicle.units):  # from the no-slip point forward to the CG
        back = no_slip_point(unit)
        c, s = np.cos(yaw[:, k]), np.sin(yaw[:, k])
        result.append((poses[:, k, 0] - back * c, poses[:, k, 1] - back * s, yaw[:, k]))
    return result
