"""Axis systems and sign conventions: the one place where vdyn states them.

Vehicle axes (ISO 8855)
    x forward, y to the left, z up; yaw rate ``r`` positive counter-clockwise seen from above (a left turn).
    Each unit of a vehicle has its own body axes at its centre of gravity (CG). Longitudinal positions of axles
    and hitches are given relative to the unit's CG, positive forward.

Steer
    Road-wheel steer angle positive to the left (it produces a positive yaw rate on a front-steered car).
    Each axle has a steer gain: its road-wheel angle per unit steer input ``delta`` (1 for a normal front axle,
    0 for an unsteered one, negative for counter-phase rear steer).

Tire axes (ISO-W, the MF-Tyre standard)
    At the contact point: x along the wheel heading, y left, z up. Longitudinal slip ``kappa = -V_sx / |V_x|``
    (positive when driving); slip angle ``alpha`` with ``tan(alpha) = V_sy / |V_x|``, positive when the contact
    patch slides to the left, so a normal tire gives ``F_y < 0`` and ``dF_y/dalpha < 0``. The tire layer
    (:mod:`vdyn.tires`) works in these axes.

Linear-model slip angle (vehicle convention)
    ``alpha = steer * delta - (v + x * r) / u`` for an axle at position ``x`` on a unit with lateral velocity
    ``v`` at its CG and forward speed ``u``. With a positive cornering stiffness ``C`` the lateral force is
    ``F_y = C * alpha``, positive to the left: ``alpha_vehicle = -alpha_ISO-W`` and
    ``C = -dF_y/dalpha_ISO-W`` (:func:`vehicle_cornering_stiffness`); the aligning moment ``M_z = -C_M alpha``
    with ``C_M = dM_z/dalpha_ISO-W``.

Side-slip angle
    ``beta = v / u`` at the CG (linearised ``atan(v/u)``), positive when the velocity points left of the x axis.

Articulation angle
    ``theta_k = psi_k - psi_{k+1}``: yaw angle of the leading unit minus that of the trailing unit at hitch k,
    positive when the leading unit has turned further left (a left turn in steady state).

Lateral acceleration
    ``a_y = dv/dt + u * r`` in body axes (not ``dv/dt``).
"""


def vehicle_cornering_stiffness(iso_slope):
    """Cornering stiffness in the vehicle convention (positive for a normal tire) from the ISO-W slope
    ``dFy/dalpha`` [N/rad]; the slip angles of the two conventions have opposite signs."""
    return -iso_slope
