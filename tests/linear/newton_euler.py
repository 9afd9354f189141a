"""Independent reference for the tests: the linear yaw-plane equations of a chain of units written with
Newton-Euler per unit and explicit hitch forces (Lagrange multipliers), in coordinates
z = (v_1..v_N, r_1..r_N, theta_1..theta_{N-1}) with the hitch constraints kept as algebraic equations.

Unit j:   m_j (dv_j/dt + u r_j) = sum_i C_ji alpha_ji + Y_{j-1} - Y_j
          I_j dr_j/dt          = sum_i x_ji C_ji alpha_ji + e_{j-1} Y_{j-1} - h_j Y_j
          alpha_ji = s_ji delta - (v_j + x_ji r_j)/u
Hitch k:  v_{k+1} + e_k r_{k+1} = v_k + h_k r_k + u theta_k,   dtheta_k/dt = r_k - r_{k+1}
Y_k is the lateral force of unit k on unit k+1 at hitch k.
"""

import numpy as np
import scipy.linalg


def reduced_system(units, hitch_leading, hitch_trailing, speed):
    """(A, B, basis): dynamics restricted to the constraint manifold z = basis @ xi."""
    n = len(units)
    u = speed
    size = 3 * n - 1
    iv, ir, ith = np.arange(n), n + np.arange(n), 2 * n + np.arange(n - 1)
    e = np.zeros((size, size))
    a = np.zeros((size, size))
    b = np.zeros(size)
    f = np.zeros((size, n - 1))
    for j, unit in enumerate(units):
        e[iv[j], iv[j]] = unit.mass
        e[ir[j], ir[j]] = unit.yaw_inertia
        a[iv[j], ir[j]] -= unit.mass * u
        for x, c, s, c_m in zip(unit.axle_x, unit.cornering_stiffness, unit.steer, unit.aligning, strict=True):
            # force C alpha at x and moment -C_M alpha, alpha = s delta - v/u - x r/u
            a[iv[j], iv[j]] -= c / u
            a[iv[j], ir[j]] -= c * x / u
            a[ir[j], iv[j]] -= (c * x - c_m) / u
            a[ir[j], ir[j]] -= (c * x - c_m) * x / u
            b[iv[j]] += c * s
            b[ir[j]] += (c * x - c_m) * s
    constraint = np.zeros((n - 1, size))
    for k in range(n - 1):
        # Y_k acts on unit k (leading) with -1 at h_k and on unit k+1 with +1 at e_k.
        f[iv[k], k] -= 1.0
        f[ir[k], k] -= hitch_leading[k]
        f[iv[k + 1], k] += 1.0
        f[ir[k + 1], k] += hitch_trailing[k]
        e[ith[k], ith[k]] = 1.0
        a[ith[k], ir[k]] = 1.0
        a[ith[k], ir[k + 1]] = -1.0
        constraint[k, iv[k + 1]] = 1.0
        constraint[k, ir[k + 1]] = hitch_trailing[k]
        constraint[k, iv[k]] = -1.0
        constraint[k, ir[k]] = -hitch_leading[k]
        constraint[k, ith[k]] = -u
    # [E -F; Cc 0] [dz; Y] = [A z + B delta; 0]
    kkt = np.block([[e, -f], [constraint, np.zeros((n - 1, n - 1))]])
    rhs_a = np.vstack([a, np.zeros((n - 1, size))])
    rhs_b = np.concatenate([b, np.zeros(n - 1)])
    a_full = np.linalg.solve(kkt, rhs_a)[:size]
    b_full = np.linalg.solve(kkt, rhs_b)[:size]
    basis = scipy.linalg.null_space(constraint) if n > 1 else np.eye(size)
    return basis.T @ a_full @ basis, basis.T @ b_full, basis, a_full, b_full


def eigenvalues(units, hitch_leading, hitch_trailing, speed):
    a, _, _, _, _ = reduced_system(units, hitch_leading, hitch_trailing, speed)
    return np.linalg.eigvals(a)


def steady_state(units, hitch_leading, hitch_trailing, speed):
    """Steady z per unit steer input, and the lateral acceleration of the lead unit per unit steer."""
    a, b, basis, _, _ = reduced_system(units, hitch_leading, hitch_trailing, speed)
    z = basis @ np.linalg.solve(a, -b)
    n = len(units)
    return z, speed * z[n]  # a_y = u r_1 in steady state


def sorted_values(values):
    values = np.asarray(values)
    return values[np.lexsort((values.imag, values.real))]
