"""Axis systems and sign conventions: the one place where vdyn states them.

Vehicle axes (ISO 8855)
    x forward, y to the left, z up; yaw rate ``r`` positive counter-clockwise seen from above (a left turn).
    Each unit of a vehicle has its own body axes at its centre of gravity (CG). Longitudinal positions of axles
    and hitches are given relative to the unit's CG, positive forward.

Steer
    Road-wheel steer angle positive to the left (it produces a positive yaw rate on a front-steered car).
    Each axle has a steer gain: its road-wheel angle per unit steer input ``delta`` (1 for a normal front axle,
    0 for an unsteered one, negative for counter-phase rear steer).

Linear-model slip angle (vehicle convention)
    ``alpha = steer * delta - (v + x * r) / u`` for an axle at position ``x`` on a unit with lateral velocity
    ``v`` at its CG and forward speed ``u``. With a positive cornering stiffness ``C`` the lateral force is
    ``F_y = C * alpha``, positive to the left. (The Magic Formula's ISO-W tire axes use the opposite sign of
    slip angle; the tire layer converts at its edge.)

Side-slip angle
    ``beta = v / u`` at the CG (linearised ``atan(v/u)``), positive when the velocity points left of the x axis.

Articulation angle
    ``theta_k = psi_k - psi_{k+1}``: yaw angle of the leading unit minus that of the trailing unit at hitch k,
    positive when the leading unit has turned further left (a left turn in steady state).

Lateral acceleration
    ``a_y = dv/dt + u * r`` in body axes (not ``dv/dt``).
"""


def axle_slip_angle(steer_angle, lateral_velocity, yaw_rate, x, speed):
    """Linear slip angle of an axle in the vehicle convention [rad].

    Parameters
    ----------
    steer_angle : numeric
        Road-wheel angle of the axle [rad], positive to the left.
    lateral_velocity : numeric
        Lateral velocity of the unit at its CG [m/s].
    yaw_rate : numeric
        Yaw rate of the unit [rad/s].
    x : numeric
        Axle position relative to the unit's CG, positive forward [m].
    speed : numeric
        Forward speed [m/s], non-zero.
    """
    return steer_angle - (lateral_velocity + x * yaw_rate) / speed
