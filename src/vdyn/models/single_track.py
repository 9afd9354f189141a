r"""Nonlinear single-track model: longitudinal, lateral and yaw motion of one unit with any number of axles.

States ``(X, Y, psi, v_x, v_y, r)``: position of the CG in the ground plane [m], yaw angle [rad], velocity in
body axes [m/s] and yaw rate [rad/s] (ISO 8855). Each axle ``i`` at ``x_i`` turns by ``s_i delta``; the velocity
of its centre in wheel axes gives the ISO-W slip angle ``alpha_i = atan2(v_lat, |v_long|)`` without small-angle
approximations, so the model holds at large slip and at low speed. Its tires (any model of
:mod:`vdyn.tires.compiled`; left and right evaluated as a mirrored pair, so the ply-steer and conicity offsets of
a Magic Formula file cancel on a symmetric vehicle) give the lateral force and
aligning moment at the axle's vertical load, which includes the quasi-static longitudinal load transfer
``-m a_x h`` shared between the front and rear axle groups by the lever rule (with the speed holder ``a_x`` is
known exactly; coasting uses the previous step's).

.. math::

    m (\dot v_x - v_y r) = \sum_i -F_{y,i} \sin\delta_i + F_\mathrm{drive}, \qquad
    m (\dot v_y + v_x r) = \sum_i F_{y,i} \cos\delta_i, \qquad
    I_z \dot r = \sum_i x_i F_{y,i} \cos\delta_i + M_{z,i}.

With ``hold_speed`` an ideal speed controller applies ``F_drive`` at the CG so that
``dv_x/dt = k (v_set - v_x)``; without it the vehicle coasts. Optional wheel spin (see :func:`derivatives`) adds
a wheel speed and a longitudinal tread deflection per axle, driven by drive and brake torques; the tire then
works in combined slip. Optional tire relaxation adds a lateral tread deflection per axle (first-order lag of
the slip angle with the relaxation length). Aerodynamic drag acts at the CG (so it shifts load by ``m a_x h``
like any longitudinal force); lift unloads the axles in proportion to their static loads.
Integration: classical Runge-Kutta (4th order) at a fixed step, compiled.
"""

import math

import numpy as np
from numba import njit, prange

from vdyn.tires.compiled import tire_force

JIT = {"cache": True, "error_model": "numpy"}
#: Axle kind of a whole-axle cornering stiffness (linear axle); tire kinds of vdyn.tires.compiled are >= 0.
AXLE_STIFFNESS = -1
N_STATES = 6  # without wheel spin; with it 6 + 2 x axles
N_AXLE_CHANNELS = 7
N_AXLE_COLUMNS = 14
#: Terminal event codes of the kernel (lift-off is reported separately, it does not stop a run).
DIVERGENCE, SPIN_OUT = 1, 2


@njit(**JIT)
def axle_force(kind, stiffness, count, left, right, fz, kappa, alpha, speed):
    """Forces [N], aligning and rolling-resistance moments [N m] of a whole axle (ISO-W) at axle load ``fz`` [N]:
    a linear axle (``kind`` < 0, lateral only) or ``count`` tires of compiled kind ``kind``, half with the
    ``left`` parameters and half with the ``right`` ones. Returns ``(fx, fy, mz, my)``."""
    if kind < 0:
        return 0.0, -stiffness * alpha, 0.0, 0.0
    per_tire = fz / count
    a = tire_force(kind, left, per_tire, kappa, alpha, speed)
    b = tire_force(kind, right, per_tire, kappa, alpha, speed)
    half = 0.5 * count
    return half * (a[0] + b[0]), half * (a[1] + b[1]), half * (a[2] + b[2]), half * (a[3] + b[3])


@njit(**JIT)
def derivatives(state, delta, drive, brake, ax_prev, p, axles, mf_left, mf_right, out, dstate):
    """Time derivative of the state into ``dstate`` [state units / s]; writes per-axle load, lateral force,
    aligning moment, slip angle, longitudinal force, longitudinal slip and wheel speed into ``out``
    (7 x axles) and returns ``(a_x, a_y)`` [m/s^2].

    ``p`` = (mass, yaw inertia, CG height, hold flag, set speed, speed gain, wheel-spin flag, relaxation flag,
    drag factor ``rho C_D A / 2`` [kg/m], lift factor ``rho C_L A / 2`` [kg/m]);
    ``axles`` rows = (x, steer gain, tire count, static load, load-transfer coefficient, tire kind, cornering
    stiffness, wheel radius, axle spin inertia, longitudinal relaxation length, low-speed tread damping, brake
    smoothing speed, lateral relaxation length, share of the lift);
    ``drive`` and ``brake`` are the axle torques [N m] (brake >= 0, opposing the spin). With wheel spin the
    state continues with the wheel speed of each axle [rad/s] and then its tread deflection ``u`` [m]:
    ``du/dt = (omega R - v) - |v| u / sigma`` and the tire sees ``kappa' = u / sigma`` (transient slip,
    Pacejka 2012 sec. 7.2), finite at standstill. With tire relaxation the state ends with the lateral tread
    deflection ``y`` [m] of each axle: ``dy/dt = v_lat - |v| y / sigma_y`` and ``tan(alpha') = y / sigma_y``.
    """
    mass, inertia, height, hold, set_speed, gain, spin, relax = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    drag, lift = p[8], p[9]
    psi, vx, vy, r = state[2], state[3], state[4], state[5]
    n = axles.shape[0]
    lateral_offset = 6 + 2 * n if spin > 0.0 else 6
    if hold > 0.0:  # the speed holder fixes a_x before any tire force is known: exact load transfer
        ax_prev = gain * (set_speed - vx) - vy * r
    force_x = force_y = moment = 0.0
    for i in range(n):
        x, delta_i = axles[i, 0], axles[i, 1] * delta
        lateral = vy + x * r
        c, s = math.cos(delta_i), math.sin(delta_i)
        v_long = vx * c + lateral * s
        v_lat = -vx * s + lateral * c
        if relax > 0.0:
            sigma_y = axles[i, 12]
            deflection_y = state[lateral_offset + i]
            dstate[lateral_offset + i] = v_lat - abs(v_long) * deflection_y / sigma_y
            alpha = math.atan(deflection_y / sigma_y)
        else:
            alpha = math.atan2(v_lat, abs(v_long))
        fz = max(axles[i, 3] + axles[i, 4] * mass * ax_prev * height - axles[i, 13] * lift * vx * vx, 0.0)
        kappa = omega = 0.0
        if spin > 0.0:
            radius, sigma = axles[i, 7], axles[i, 9]
            omega, deflection = state[6 + i], state[6 + n + i]
            kappa = deflection / sigma
            slip_speed = omega * radius - v_long
            dstate[6 + n + i] = slip_speed - abs(v_long) * deflection / sigma
        fx, fy, mz, my = axle_force(
            int(axles[i, 5]), axles[i, 6], axles[i, 2], mf_left[i], mf_right[i], fz, kappa, alpha, v_long
        )
        if spin > 0.0:  # tread damping that fades out by 1 m/s, and the wheel's spin equation
            fx += axles[i, 10] * slip_speed * max(0.0, 1.0 - abs(v_long))
            brake_torque = brake[i] * min(max(omega / axles[i, 11], -1.0), 1.0)
            dstate[6 + i] = (drive[i] - brake_torque - radius * fx + my) / axles[i, 8]
        force_x += fx * c - fy * s
        force_y += fx * s + fy * c
        moment += x * (fx * s + fy * c) + mz
        out[0, i], out[1, i], out[2, i], out[3, i] = fz, fy, mz, alpha
        out[4, i], out[5, i], out[6, i] = fx, kappa, omega
    force_x -= drag * vx * abs(vx)
    holder = mass * (gain * (set_speed - vx) - vy * r) - force_x if hold > 0.0 else 0.0
    ax = (force_x + holder) / mass
    ay = force_y / mass
    dstate[0] = vx * math.cos(psi) - vy * math.sin(psi)
    dstate[1] = vx * math.sin(psi) + vy * math.cos(psi)
    dstate[2] = r
    dstate[3] = ax + vy * r
    dstate[4] = ay - vx * r
    dstate[5] = moment / inertia
    return ax, ay


@njit(**JIT)
def integrate(
    state0, steer, drive, brake, dt, p, axles, mf_left, mf_right, spin_limit, states, accelerations, axle_channels,
    ax0=0.0,
):  # fmt: skip
    """Fixed-step RK4 from ``state0``; ``steer`` (2n+1) and the axle torques ``drive``, ``brake`` (2n+1 x axles)
    hold the inputs at ``t_k`` and ``t_k + dt/2``. Fills ``states`` (n+1 x states), ``accelerations``
    (n+1 x 2) and ``axle_channels`` (n+1 x 7 x axles) and returns ``(steps done, event code, event step,
    lift-off step)``; a terminal event stops the loop. ``ax0`` [m/s^2] is the longitudinal acceleration before
    the first step (for a run continued in chunks)."""
    n = (steer.shape[0] - 1) // 2
    size = state0.shape[0]
    state = state0.copy()
    stage, k1, k2, k3, k4 = np.empty(size), np.empty(size), np.empty(size), np.empty(size), np.empty(size)
    ax_prev = ax0
    scratch = np.empty((7, axles.shape[0]))
    lift_off = -1
    for k in range(n + 1):
        j = 2 * k
        ax, ay = derivatives(state, steer[j], drive[j], brake[j], ax_prev, p, axles, mf_left, mf_right,
                             axle_channels[k], k1)  # fmt: skip
        states[k] = state
        accelerations[k, 0], accelerations[k, 1] = ax, ay
        if not (math.isfinite(ax) and math.isfinite(ay) and _all_finite(state)):
            return k, DIVERGENCE, k, lift_off
        if lift_off < 0 and _any_unloaded(axle_channels[k, 0]):
            lift_off = k
        if abs(math.atan2(state[4], abs(state[3]))) > spin_limit:
            return k + 1, SPIN_OUT, k, lift_off
        if k == n:
            break
        h = j + 1
        for m in range(size):
            stage[m] = state[m] + 0.5 * dt * k1[m]
        derivatives(stage, steer[h], drive[h], brake[h], ax_prev, p, axles, mf_left, mf_right, scratch, k2)
        for m in range(size):
            stage[m] = state[m] + 0.5 * dt * k2[m]
        derivatives(stage, steer[h], drive[h], brake[h], ax_prev, p, axles, mf_left, mf_right, scratch, k3)
        for m in range(size):
            stage[m] = state[m] + dt * k3[m]
        derivatives(stage, steer[j + 2], drive[j + 2], brake[j + 2], ax_prev, p, axles, mf_left, mf_right, scratch,
                    k4)  # fmt: skip
        for m in range(size):
            state[m] += dt / 6.0 * (k1[m] + 2.0 * k2[m] + 2.0 * k3[m] + k4[m])
        ax_prev = ax
    return n + 1, 0, -1, lift_off


@njit(**JIT)
def _all_finite(values):
    for value in values:
        if not math.isfinite(value):
            return False
    return True


@njit(**JIT)
def _any_unloaded(loads):
    for load in loads:
        if load <= 0.0:
            return True
    return False


@njit(parallel=True, **JIT)
def integrate_batch(
    state0, steer, drive, brake, dt, p, axles, left, right, spin_limit, states, accelerations, axle_channels, report
):
    """:func:`integrate` for many variants (first axis of every array) over all cores; ``report`` (variants x 4)
    receives ``(steps done, event code, event step, lift-off step)`` of each."""
    for v in prange(state0.shape[0]):
        done, code, at, lift = integrate(
            state0[v], steer[v], drive[v], brake[v], dt, p[v], axles[v], left[v], right[v], spin_limit, states[v],
            accelerations[v], axle_channels[v],
        )  # fmt: skip
        report[v, 0], report[v, 1], report[v, 2], report[v, 3] = done, code, at, lift
