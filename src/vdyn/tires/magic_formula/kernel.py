r"""Compiled Magic Formula evaluation (MF 5.2 / PAC2002, MF 6.1, MF 6.2), steady state, no turn slip.

:func:`mf_point` evaluates one operating point from a parameter vector ``p`` (see
:mod:`~vdyn.tires.magic_formula.coefficients`) and returns a tuple indexed by :class:`Out`; :func:`mf_forces`,
the forces and moments alone, is what simulation kernels call. :func:`mf_batch` loops over arrays in compiled,
vectorised code. The elementary functions are :mod:`vdyn.vector_math`'s, so that loops over points vectorise.

Inputs follow the MF-Tyre standard (ISO-W axes, :mod:`vdyn.conventions`): vertical load ``fz`` [N], longitudinal
slip ``kappa = -V_sx/|V_x|`` [-], slip angle ``alpha`` with ``tan(alpha) = V_sy/|V_x|`` [rad], inclination
``gamma`` [rad], forward speed of the wheel centre ``vx`` [m/s], inflation pressure [Pa] (<= 0: the file's
INFLPRES), wheel spin ``omega`` [rad/s] (0: estimated from ``vx`` and ``kappa``).

Equations: Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. (2012), sec. 4.3.2 (4.E1-4.E78), with the choices of
the TNO solver as documented by MFeval (Furlan, 2020) where the book differs: the aligning-moment trail and
residual torque use Besselink et al. (2010) eqs. (A54)-(A60), the trail is scaled by LFZO, the moment arm
``s`` uses FNOMIN, the overturning moment is the TNO-manual form with QSX12-14, the rolling resistance is
eq. (A48) (negative in ISO-W), MF 5.2 keeps its manual forms of SHy (PHY3), Mz, My, contact length and
relaxation lengths. Input limits: the ``[*_RANGE]`` sections clip fz, kappa, alpha, gamma and pressure (the
bits of ``Out.CLIPPED`` say which); below VXLOW the slips and shifts are reduced smoothly (MFeval's low-speed
mode). TYRESIDE mirroring: ``p[C.MIRROR] = -1`` mirrors the lateral characteristics.
"""

import enum
import math

from numba import njit, prange

from vdyn import vector_math as vm
from vdyn.tires.magic_formula.coefficients import C

Out = enum.IntEnum(
    "Out",
    [
        (name, i)
        for i, name in enumerate(
            [
                "FX", "FY", "MZ", "MX", "MY", "TRAIL", "RESIDUAL_TORQUE", "LOADED_RADIUS", "EFFECTIVE_RADIUS",
                "DEFLECTION", "CONTACT_HALF_LENGTH", "CONTACT_HALF_WIDTH", "SLIP_STIFFNESS", "CORNERING_STIFFNESS",
                "MU_X", "MU_Y", "RELAXATION_X", "RELAXATION_Y", "OMEGA", "CLIPPED",
            ]
        )
    ],
)  # fmt: skip
N_OUT = len(Out)

#: Bits of ``Out.CLIPPED``: which input was clipped to its ``[*_RANGE]``.
CLIP_BITS = {"fz": 1, "kappa": 2, "alpha": 4, "gamma": 8, "pressure": 16}

EPS = 1e-6  # Pacejka (4.E6a)
JIT = {"cache": True, "error_model": "numpy", "fastmath": {"nsz", "arcp", "contract", "afn", "reassoc"}}


@njit(inline="always", **JIT)
def _sign(x):
    return 1.0 if x >= 0.0 else -1.0


@njit(inline="always", **JIT)
def _magic(b, c, d, e, x):
    """The Magic Formula ``D sin(C atan(B x - E (B x - atan(B x))))``."""
    bx = b * x
    return d * vm.sin(c * vm.atan(bx - e * (bx - vm.atan(bx))))


@njit(inline="always", **JIT)
def _cos_atan(x):
    """``cos(atan(x))`` without the trigonometry."""
    return 1.0 / math.sqrt(1.0 + x * x)


@njit(inline="always", **JIT)
def _weight(b, c, e, x):
    """Combined-slip weighting cosine ``cos(C atan(B x - E (B x - atan(B x))))``."""
    bx = b * x
    return vm.cos(c * vm.atan(bx - e * (bx - vm.atan(bx))))


@njit(**JIT)
def _fz_mf62(p, rl, gamma, omega, romega, dpi, fx, fy):
    """MF 6.2 vertical force at loaded radius ``rl`` and the deflection (MF-Swift 6.2 manual)."""
    r0, fz0 = p[C.UNLOADED_RADIUS], p[C.FNOMIN]
    q_fz1 = math.sqrt(max((p[C.VERTICAL_STIFFNESS] * r0 / fz0) ** 2 - 4.0 * p[C.Q_FZ2], 0.0))
    ratio = rl / romega
    camber_shift = (p[C.Q_FYS1] + p[C.Q_FYS2] * ratio + p[C.Q_FYS3] * ratio**2) * gamma
    rho_free = max(romega - rl, 0.0)
    tread_width = (1.075 - 0.5 * p[C.ASPECT_RATIO]) * p[C.WIDTH]
    denominator = (p[C.Q_CAM1] * romega + p[C.Q_CAM2] * romega**2) * gamma
    rho_camber = 0.0
    if abs(gamma) > 1e-15 and abs(denominator) > 1e-15:
        numerator = (p[C.Q_CAM1] * rl + p[C.Q_CAM2] * rl**2) * gamma
        rho_camber = (numerator / denominator) ** 2 * (tread_width / 8.0) * abs(math.tan(gamma))
        rho_camber -= p[C.Q_CAM3] * rho_free * abs(gamma)
    rho = max(rho_free + rho_camber, 1e-12)
    correction = (
        1.0
        + p[C.Q_V2] * (r0 / p[C.LONGVL]) * abs(omega)
        - (p[C.Q_FCX] * fx / fz0) ** 2
        - ((rho / r0) ** p[C.Q_FCY2] * p[C.Q_FCY] * (fy - camber_shift) / fz0) ** 2
    ) * (1.0 + p[C.PFZ1] * dpi)
    return correction * (q_fz1 * rho / r0 + p[C.Q_FZ2] * (rho / r0) ** 2) * fz0, rho


@njit(**JIT)
def _loaded_radius(p, fz, fz_low, gamma, omega, romega, dpi, fx, fy, version):
    """Deflection [m] and loaded radius [m] of the vertical model."""
    r0, fz0 = p[C.UNLOADED_RADIUS], p[C.FNOMIN]
    if version == 62.0:  # implicit in the loaded radius: secant iteration
        x0, x1 = 0.95 * r0, r0
        y0 = _fz_mf62(p, x0, gamma, omega, romega, dpi, fx, fy)[0] - fz
        y1 = _fz_mf62(p, x1, gamma, omega, romega, dpi, fx, fy)[0] - fz
        x = x1
        for _ in range(30):
            if abs(y1 - y0) < 1e-15:
                break
            x = x1 - (x1 - x0) / (y1 - y0) * y1
            y = _fz_mf62(p, x, gamma, omega, romega, dpi, fx, fy)[0] - fz
            if abs(y) <= 1e-6 * fz0:
                break
            x0, y0, x1, y1 = x1, y1, x, y
        rho = _fz_mf62(p, x, gamma, omega, romega, dpi, fx, fy)[1]
        return (1e-6 if fz == 0.0 else rho), x
    q_fz1 = math.sqrt(max((p[C.VERTICAL_STIFFNESS] * r0 / fz0) ** 2 - 4.0 * p[C.Q_FZ2], 0.0))
    scale = (
        (
            1.0
            + p[C.Q_V2] * (r0 / p[C.LONGVL]) * abs(omega)
            - (p[C.Q_FCX] * fx / fz0) ** 2
            - (p[C.Q_FCY] * fy / fz0) ** 2
        )
        * (1.0 + p[C.PFZ1] * dpi)
        * fz0
    )
    c = -fz_low / max(scale, 1e-15)
    a2 = p[C.Q_FZ2]
    x = -c / q_fz1 if a2 == 0.0 else (-q_fz1 + math.sqrt(max(q_fz1**2 - 4.0 * a2 * c, 0.0))) / (2.0 * a2)
    rho = max(x * r0, 0.0)
    return (1e-6 if fz_low == 0.0 else rho), max(romega - rho, 0.0)


@njit(inline="always", **JIT)
def _inputs(p, fz, kappa, alpha, gamma, vx, pressure):
    """Inputs after mirroring, low-speed reduction and the ``[*_RANGE]`` limits.

    Returns ``(fz, kappa, alpha, tan_alpha, gamma, pressure, smooth, clipped, raw_fz, raw_kappa, fz_low)``:
    ``smooth`` is the low-speed factor of the shifts, ``raw_*`` the unclipped values, ``fz_low`` the load used by
    Mz and the vertical model.
    """
    mirror = p[C.MIRROR]
    alpha *= mirror
    gamma *= mirror
    clipped = 0.0
    raw_fz = fz if fz > 0.0 else 0.0
    raw_kappa = kappa
    press = pressure if pressure > 0.0 else p[C.INFLPRES]
    vxlow = p[C.VXLOW]
    smooth = 1.0
    if vxlow > 0.0 and abs(vx) <= vxlow:
        kappa *= abs(vx) / vxlow
        smooth = 1.0 - 0.5 * (1.0 + vm.cos(math.pi * vx / vxlow))
    tan_alpha = vm.tan(alpha)
    speed_sum = abs(vx) + abs(tan_alpha * vx)
    if vxlow > 0.0 and speed_sum < vxlow:  # low-speed reduction of the slip angle
        alpha *= speed_sum / vxlow
        tan_alpha = vm.tan(alpha)
    if alpha < p[C.ALPMIN] or alpha > p[C.ALPMAX]:
        alpha = min(max(alpha, p[C.ALPMIN]), p[C.ALPMAX])
        tan_alpha = vm.tan(alpha)
        clipped += 4.0
    if gamma < p[C.CAMMIN] or gamma > p[C.CAMMAX]:
        gamma = min(max(gamma, p[C.CAMMIN]), p[C.CAMMAX])
        clipped += 8.0
    fz = raw_fz
    if fz > p[C.FZMAX]:
        fz = p[C.FZMAX]
        clipped += 1.0
    if press < p[C.PRESMIN] or press > p[C.PRESMAX]:
        press = min(max(press, p[C.PRESMIN]), p[C.PRESMAX])
        clipped += 16.0
    if kappa < p[C.KPUMIN] or kappa > p[C.KPUMAX]:
        kappa = min(max(kappa, p[C.KPUMIN]), p[C.KPUMAX])
        clipped += 2.0
    fz_low = 0.0 if raw_fz <= 0.0 else max(fz, p[C.FZMIN])
    return fz, kappa, alpha, tan_alpha, gamma, press, smooth, clipped, raw_fz, raw_kappa, fz_low


@njit(inline="always", **JIT)
def mf_forces(p, fz, kappa, alpha, gamma, vx, pressure):
    """Forces and moments at one operating point; see the module docstring for inputs and units.

    Returns ``(fx, fy, mz, mx, my, trail, residual_torque, slip_stiffness, cornering_stiffness, mu_x, mu_y,
    clipped)``: forces [N] and moments [N m] in ISO-W axes, the pneumatic trail [m], stiffnesses [N] and
    [N/rad], friction [-] and the clip bits. Branch-free enough for LLVM to vectorise a loop of calls.
    """
    version = p[C.VERSION]
    mf52 = version == 52.0
    mirror = p[C.MIRROR]
    fz, kappa, alpha, tan_alpha, gamma, press, smooth, clipped, raw_fz, raw_kappa, fz_low = _inputs(
        p, fz, kappa, alpha, gamma, vx, pressure
    )
    vxlow = p[C.VXLOW]

    # --- basic quantities (4.E1-4.E8) -----------------------------------------------------------------------
    r0, fz0, v0 = p[C.UNLOADED_RADIUS], p[C.FNOMIN], p[C.LONGVL]
    fz0p = p[C.LFZO] * fz0
    dfz = (fz - fz0p) / fz0p
    dpi = (press - p[C.NOMPRES]) / p[C.NOMPRES]
    sign_vx = _sign(vx)
    alpha_s = tan_alpha * sign_vx
    gamma_s = vm.sin(gamma)
    gamma_y = gamma_s * p[C.LGAY] if mf52 else gamma_s
    gamma_z = gamma_s * p[C.LGAZ] if mf52 else gamma_s
    gamma_x = gamma * p[C.LGAX] if mf52 else gamma
    vsy = tan_alpha * abs(vx)
    slip_speed = math.sqrt((kappa * vx) ** 2 + vsy**2)
    cos_alpha_p = min(max(vx / (math.sqrt(vx**2 + vsy**2) + EPS), -1.0), 1.0)  # cos(alpha'), (4.E6)
    lmux = p[C.LMUX] / (1.0 + p[C.LMUV] * slip_speed / v0)
    lmuy = p[C.LMUY] / (1.0 + p[C.LMUV] * slip_speed / v0)

    # --- pure longitudinal slip (4.E9-4.E18) ----------------------------------------------------------------
    cx = p[C.PCX1] * p[C.LCX]
    mux = (p[C.PDX1] + p[C.PDX2] * dfz) * (1.0 + p[C.PPX3] * dpi + p[C.PPX4] * dpi**2)
    mux *= (1.0 - p[C.PDX3] * gamma_x**2) * lmux
    if fz == 0.0:
        mux = 0.0
    dx = mux * fz
    kxk = fz * (p[C.PKX1] + p[C.PKX2] * dfz) * vm.exp(p[C.PKX3] * dfz)
    kxk *= (1.0 + p[C.PPX1] * dpi + p[C.PPX2] * dpi**2) * p[C.LKX]
    bx = kxk / (cx * dx + EPS * _sign(dx))
    shx = (p[C.PHX1] + p[C.PHX2] * dfz) * p[C.LHX] * smooth
    svx = fz * (p[C.PVX1] + p[C.PVX2] * dfz) * p[C.LVX] * lmux * smooth
    kappa_x = kappa + shx
    ex = (p[C.PEX1] + p[C.PEX2] * dfz + p[C.PEX3] * dfz**2) * (1.0 - p[C.PEX4] * _sign(kappa_x)) * p[C.LEX]
    fx0 = _magic(bx, cx, dx, min(ex, 1.0), kappa_x) + svx
    if vx < 0.0:
        fx0 = -fx0

    # --- pure side slip (4.E19-4.E30) -----------------------------------------------------------------------
    pressure_ky = 1.0 + p[C.PPY1] * dpi
    kya = p[C.PKY1] * fz0p * pressure_ky * (1.0 - p[C.PKY3] * abs(gamma_y)) * p[C.LKY]
    kya *= vm.sin(p[C.PKY4] * vm.atan((fz / fz0p) / ((p[C.PKY2] + p[C.PKY5] * gamma_y**2) * (1.0 + p[C.PPY2] * dpi))))
    svy_gamma = fz * (p[C.PVY3] + p[C.PVY4] * dfz) * gamma_y * p[C.LKYC] * lmuy
    if mf52:
        shy = (p[C.PHY1] + p[C.PHY2] * dfz) * p[C.LHY] + p[C.PHY3] * gamma_y * p[C.LKYC]
    else:
        kyg0 = fz * (p[C.PKY6] + p[C.PKY7] * dfz) * (1.0 + p[C.PPY5] * dpi) * p[C.LKYC]
        shy = (p[C.PHY1] + p[C.PHY2] * dfz) * p[C.LHY] + (kyg0 * gamma_y - svy_gamma) / (kya + EPS * _sign(kya))
    svy_0 = fz * (p[C.PVY1] + p[C.PVY2] * dfz) * p[C.LVY] * lmuy
    shy *= smooth
    svy = (svy_0 + svy_gamma) * smooth
    alpha_y = alpha_s + shy
    cy = p[C.PCY1] * p[C.LCY]
    muy_0 = (p[C.PDY1] + p[C.PDY2] * dfz) * (1.0 + p[C.PPY3] * dpi + p[C.PPY4] * dpi**2) * lmuy
    muy = muy_0 * (1.0 - p[C.PDY3] * gamma_y**2)
    if fz == 0.0:
        muy = muy_0 = 0.0
    dy = muy * fz
    ey = (p[C.PEY1] + p[C.PEY2] * dfz) * p[C.LEY]
    ey *= 1.0 + p[C.PEY5] * gamma_y**2 - (p[C.PEY3] + p[C.PEY4] * gamma_y) * _sign(alpha_y)
    by = kya / (cy * dy + EPS * _sign(dy))
    fy0 = _magic(by, cy, dy, min(ey, 1.0), alpha_y) + svy
    if vx < 0.0:
        fy0 = -fy0

    # --- combined slip (4.E50-4.E67) ------------------------------------------------------------------------
    exa = min(p[C.REX1] + p[C.REX2] * dfz, 1.0)
    bxa = (p[C.RBX1] + p[C.RBX3] * gamma_s**2) * _cos_atan(p[C.RBX2] * kappa) * p[C.LXAL]
    shxa = p[C.RHX1]
    fx = fx0 * _weight(bxa, p[C.RCX1], exa, alpha_s + shxa)
    if shxa != 0.0:
        fx /= _weight(bxa, p[C.RCX1], exa, shxa)

    dvyk = muy * fz * (p[C.RVY1] + p[C.RVY2] * dfz + p[C.RVY3] * gamma_s) * _cos_atan(p[C.RVY4] * alpha_s)
    svyk = 0.0
    if dvyk != 0.0 and kappa != 0.0:
        svyk = dvyk * vm.sin(p[C.RVY5] * vm.atan(p[C.RVY6] * kappa)) * p[C.LVYKA] * smooth
    shyk = p[C.RHY1] + p[C.RHY2] * dfz
    eyk = min(p[C.REY1] + p[C.REY2] * dfz, 1.0)
    byk = (p[C.RBY1] + p[C.RBY4] * gamma_s**2) * _cos_atan(p[C.RBY2] * (alpha_s - p[C.RBY3])) * p[C.LYKA]
    gyk = _weight(byk, p[C.RCY1], eyk, kappa + shyk)
    if shyk != 0.0:
        gyk /= _weight(byk, p[C.RCY1], eyk, shyk)
    fy = gyk * fy0 + svyk

    # --- aligning moment (4.E31-4.E49, 4.E71-4.E78; Besselink A54-A60) ----------------------------------------
    kya_p = kya + EPS * _sign(kya)
    alpha_r = alpha_s + shy + svy / kya_p
    alpha_t = alpha_s + p[C.QHZ1] + p[C.QHZ2] * dfz + (p[C.QHZ3] + p[C.QHZ4] * dfz) * gamma_z
    bt = (p[C.QBZ1] + p[C.QBZ2] * dfz + p[C.QBZ3] * dfz**2) * (1.0 + p[C.QBZ4] * gamma + p[C.QBZ5] * abs(gamma))
    bt *= p[C.LKY] / lmuy
    ct = p[C.QCZ1]
    dt = (p[C.QDZ1] + p[C.QDZ2] * dfz) * (1.0 - p[C.PPZ1] * dpi) * (1.0 + p[C.QDZ3] * gamma + p[C.QDZ4] * gamma**2)
    dt *= fz_low * (r0 / fz0p) * p[C.LTR]
    et = (p[C.QEZ1] + p[C.QEZ2] * dfz + p[C.QEZ3] * dfz**2) * (
        1.0 + (p[C.QEZ4] + p[C.QEZ5] * gamma_z) * (2.0 / math.pi) * vm.atan(bt * ct * alpha_t)
    )
    et = min(et, 1.0)
    br = p[C.QBZ9] * p[C.LKY] / lmuy + p[C.QBZ10] * by * cy
    dr = (p[C.QDZ6] + p[C.QDZ7] * dfz) * p[C.LRES]
    dr += ((p[C.QDZ8] + p[C.QDZ9] * dfz) * (1.0 + p[C.PPZ2] * dpi) + (p[C.QDZ10] + p[C.QDZ11] * dfz) * abs(gamma_z)) * (
        gamma_z * p[C.LKZC]
    )
    dr *= fz_low * r0 * lmuy * sign_vx * vm.cos(alpha_s)
    slip_ratio = (kxk / kya_p) ** 2 * kappa**2
    alpha_r_eq = vm.atan(math.sqrt(vm.tan(alpha_r) ** 2 + slip_ratio)) * _sign(alpha_r)
    alpha_t_eq = vm.atan(math.sqrt(vm.tan(alpha_t) ** 2 + slip_ratio)) * _sign(alpha_t)
    arm = r0 * (p[C.SSZ1] + p[C.SSZ2] * fy / fz0 + (p[C.SSZ3] + p[C.SSZ4] * dfz) * gamma) * p[C.LS]
    residual = dr * _cos_atan(br * alpha_r_eq) * smooth
    trail = dt * _weight(bt, ct, et, alpha_t_eq) * cos_alpha_p * p[C.LFZO] * smooth
    if mf52:
        mz = -trail * (fy - svyk) + residual + arm * fx
    elif gamma_y == 0.0 and smooth == 1.0:  # Fy0 is already the zero-camber curve
        mz = -trail * gyk * fy0 + residual + arm * fx
    else:  # Fy' = Gyk Fy0(gamma = 0)
        kya_0 = p[C.PKY1] * fz0p * pressure_ky * p[C.LKY]
        kya_0 *= vm.sin(p[C.PKY4] * vm.atan((fz / fz0p) / (p[C.PKY2] * (1.0 + p[C.PPY2] * dpi))))
        alpha_y0 = alpha_s + (p[C.PHY1] + p[C.PHY2] * dfz) * p[C.LHY]
        dy_0 = muy_0 * fz
        ey_0 = min((p[C.PEY1] + p[C.PEY2] * dfz) * (1.0 - p[C.PEY3] * _sign(alpha_y0)) * p[C.LEY], 1.0)
        fy0_flat = _magic(kya_0 / (cy * dy_0 + EPS * _sign(dy_0)), cy, dy_0, ey_0, alpha_y0) + svy_0
        if vx < 0.0:
            fy0_flat = -fy0_flat
        mz = -trail * gyk * fy0_flat + residual + arm * fx

    # --- overturning moment (TNO manual, Besselink eq. 49) -------------------------------------------------
    fz_mx = fz * (fz / p[C.FZMIN]) ** 2 if fz < p[C.FZMIN] else fz
    mx_terms = p[C.QSX1] * p[C.LVMX] - p[C.QSX2] * gamma * (1.0 + p[C.PPMX1] * dpi) + p[C.QSX3] * fy / fz0
    if p[C.QSX4] != 0.0:
        mx_terms += (
            p[C.QSX4]
            * vm.cos(p[C.QSX5] * vm.atan((p[C.QSX6] * fz_mx / fz0) ** 2))
            * vm.sin(p[C.QSX7] * gamma + p[C.QSX8] * vm.atan(p[C.QSX9] * fy / fz0))
        )
    if p[C.QSX10] != 0.0 and gamma != 0.0:
        mx_terms += p[C.QSX10] * vm.atan(p[C.QSX11] * fz_mx / fz0) * gamma
    mx = r0 * fz_mx * p[C.LMX] * mx_terms
    mx += r0 * p[C.LMX] * (fy * (p[C.QSX13] + p[C.QSX14] * abs(gamma)) - fz_mx * p[C.QSX12] * gamma * abs(gamma))

    # --- rolling resistance (Besselink A48; MF 5.2 manual) -----------------------------------------------------
    fz_my = raw_fz * (raw_fz / p[C.FZMIN]) if raw_fz < p[C.FZMIN] else raw_fz
    speed_terms = p[C.QSY1] + p[C.QSY2] * fx / fz0 + p[C.QSY3] * abs(vx / v0) + p[C.QSY4] * (vx / v0) ** 4
    if mf52:
        my = -r0 * fz_my * p[C.LMY] * speed_terms
    else:
        my = -r0 * fz0 * p[C.LMY] * (speed_terms + (p[C.QSY5] + p[C.QSY6] * fz_my / fz0) * gamma**2)
        my *= vm.power(fz_my / fz0, p[C.QSY7])
        if press != p[C.NOMPRES]:
            my *= vm.power(press / p[C.NOMPRES], p[C.QSY8])
    if vx == 0.0:
        my = 0.0
    else:
        if vx < 0.0:
            my = -my
        high = vxlow / abs(vx) - 1.0
        low = -1.0 - vxlow - high
        if low <= raw_kappa <= high:
            my *= vm.sin(0.5 * math.pi * (raw_kappa + 1.0) / (high + 1.0))
        elif raw_kappa < low:
            my = -my

    return (
        fx, mirror * fy, mirror * mz, mirror * mx, my, trail, mirror * residual, kxk, kya, mux, muy, clipped,
    )  # fmt: skip


@njit(**JIT)
def _vertical(p, fz, kappa, alpha, gamma, vx, pressure, omega, fx, fy, kxk, kya):
    """Loaded and effective rolling radius, deflection, contact patch and relaxation lengths [m], and the spin.

    ``fx``, ``fy``, ``kxk``, ``kya`` are :func:`mf_forces`' outputs at the same point. Returns ``(loaded_radius,
    effective_radius, deflection, contact_half_length, contact_half_width, relaxation_x, relaxation_y, omega)``.
    """
    fz, kappa, alpha, tan_alpha, gamma, press, smooth, clipped, raw_fz, raw_kappa, fz_low = _inputs(
        p, fz, kappa, alpha, gamma, vx, pressure
    )
    fy *= p[C.MIRROR]
    version = p[C.VERSION]
    mf52 = version == 52.0
    r0, fz0, v0 = p[C.UNLOADED_RADIUS], p[C.FNOMIN], p[C.LONGVL]
    fz0p = p[C.LFZO] * fz0
    dfz = (fz - fz0p) / fz0p
    dpi = (press - p[C.NOMPRES]) / p[C.NOMPRES]
    cz = p[C.VERTICAL_STIFFNESS] * (1.0 + p[C.PFZ1] * dpi)
    load_term = (fz0 / cz) * (p[C.DREFF] * math.atan(p[C.BREFF] * raw_fz / fz0) + p[C.FREFF] * raw_fz / fz0)
    if omega != 0.0:
        romega = r0 * (p[C.Q_RE0] + p[C.Q_V1] * (omega * r0 / v0) ** 2)
        re = romega - load_term
    else:
        re = 0.965 * r0
        romega = r0 * p[C.Q_RE0]
        for _ in range(30):
            previous = re
            omega = vx * (1.0 + raw_kappa) / re
            romega = r0 * (p[C.Q_RE0] + p[C.Q_V1] * (omega * r0 / v0) ** 2)
            re = romega - load_term
            if abs(re - previous) < 1e-9:
                break
    rho, rl = _loaded_radius(p, raw_fz, fz_low, gamma, omega, romega, dpi, fx, fy, version)
    bottom = p[C.RIM_RADIUS] + p[C.BOTTOM_OFFST]
    fz_patch = (r0 - bottom) * cz if r0 - raw_fz / cz < bottom else raw_fz
    if mf52:
        q_a1, q_a2 = p[C.Q_A1], p[C.Q_A2]
        if q_a1 == 0.0 and q_a2 == 0.0:
            y = math.log10(r0 * p[C.VERTICAL_STIFFNESS] / fz0)
            q_a1 = -0.0388 * y**3 + 0.2509 * y**2 - 0.6283 * y + 0.6279
            q_a2 = 1.693 * q_a1**2
        half_length = r0 * (q_a2 * fz_patch / fz0 + q_a1 * math.sqrt(fz_patch / fz0))
        half_width = p[C.WIDTH] / 2.0
    else:
        n = fz_patch / (cz * r0)
        half_length = r0 * (p[C.Q_RA2] * n + p[C.Q_RA1] * math.sqrt(n))
        half_width = p[C.WIDTH] * (p[C.Q_RB2] * n + p[C.Q_RB1] * n ** (1.0 / 3.0))
    if mf52:
        sigma_x = (p[C.PTX1] + p[C.PTX2] * dfz) * math.exp(-p[C.PTX3] * dfz) * p[C.LSGKP] * r0 * fz / fz0
        sigma_y = p[C.PTY1] * math.sin(2.0 * math.atan(fz / (p[C.PTY2] * fz0p))) * (1.0 - p[C.PKY3] * abs(gamma))
        sigma_y *= r0 * p[C.LFZO] * p[C.LSGAL]
    else:
        stiffness_x = p[C.LONGITUDINAL_STIFFNESS] * (1.0 + p[C.PCFX1] * dfz + p[C.PCFX2] * dfz**2)
        stiffness_y = p[C.LATERAL_STIFFNESS] * (1.0 + p[C.PCFY1] * dfz + p[C.PCFY2] * dfz**2)
        sigma_x = abs(kxk / (stiffness_x * (1.0 + p[C.PCFX3] * dpi)))
        sigma_y = abs(kya / (stiffness_y * (1.0 + p[C.PCFY3] * dpi)))
    return rl, re, rho, half_length, half_width, sigma_x, sigma_y, omega


@njit(**JIT)
def mf_point(p, fz, kappa, alpha, gamma, vx, pressure, omega, full):
    """Evaluate the Magic Formula at one operating point; see the module docstring for inputs and units.

    ``full`` False skips the vertical model, contact patch and relaxation lengths (their outputs are 0).
    Returns a tuple of :data:`N_OUT` floats indexed by :class:`Out` (forces [N], moments [N m], lengths [m],
    stiffnesses [N] and [N/rad] in ISO-W signs, friction [-], spin [rad/s], clip bits).
    """
    fx, fy, mz, mx, my, trail, residual, kxk, kya, mux, muy, clipped = mf_forces(
        p, fz, kappa, alpha, gamma, vx, pressure
    )
    rl = re = rho = half_length = half_width = sigma_x = sigma_y = 0.0
    if full:
        rl, re, rho, half_length, half_width, sigma_x, sigma_y, omega = _vertical(
            p, fz, kappa, alpha, gamma, vx, pressure, omega, fx, fy, kxk, kya
        )
    return (
        fx, fy, mz, mx, my, trail, residual, rl, re, rho, half_length, half_width, kxk, kya, mux, muy,
        sigma_x, sigma_y, omega, clipped,
    )  # fmt: skip


@njit(parallel=True, **JIT)
def mf_batch(p, fz, kappa, alpha, gamma, vx, pressure, omega, full, out):
    """:func:`mf_point` over 1-D arrays of equal length into ``out`` (N_OUT x n, a row per :class:`Out` field).

    The points run in parallel, and the forces compile to SIMD code: the structure-of-arrays layout, the
    branch-free :mod:`vdyn.vector_math` functions and a parallel loop (whose arrays numba marks as not aliased)
    let LLVM vectorise the loop. The vertical model (iterative) follows in a second loop.
    """
    n = fz.shape[0]
    for i in prange(n):
        fx, fy, mz, mx, my, trail, residual, kxk, kya, mux, muy, clipped = mf_forces(
            p, fz[i], kappa[i], alpha[i], gamma[i], vx[i], pressure[i]
        )
        out[Out.FX, i], out[Out.FY, i], out[Out.MZ, i], out[Out.MX, i], out[Out.MY, i] = fx, fy, mz, mx, my
        out[Out.TRAIL, i], out[Out.RESIDUAL_TORQUE, i], out[Out.CLIPPED, i] = trail, residual, clipped
        out[Out.SLIP_STIFFNESS, i], out[Out.CORNERING_STIFFNESS, i] = kxk, kya
        out[Out.MU_X, i], out[Out.MU_Y, i], out[Out.OMEGA, i] = mux, muy, omega[i]
    for i in prange(n if full else 0):
        values = _vertical(
            p, fz[i], kappa[i], alpha[i], gamma[i], vx[i], pressure[i], omega[i], out[Out.FX, i], out[Out.FY, i],
            out[Out.SLIP_STIFFNESS, i], out[Out.CORNERING_STIFFNESS, i],
        )  # fmt: skip
        out[Out.LOADED_RADIUS, i], out[Out.EFFECTIVE_RADIUS, i], out[Out.DEFLECTION, i] = values[:3]
        out[Out.CONTACT_HALF_LENGTH, i], out[Out.CONTACT_HALF_WIDTH, i] = values[3], values[4]
        out[Out.RELAXATION_X, i], out[Out.RELAXATION_Y, i], out[Out.OMEGA, i] = values[5:]
