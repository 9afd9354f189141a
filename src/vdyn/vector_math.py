r"""Elementary functions that compile to SIMD code inside numba loops: atan, sin, cos, tan, exp, log, power.

numba's ``math.atan`` and friends call the C library one value at a time, so a loop that calls them cannot be
vectorised (the PyPI build of LLVM has no vector math library). These versions are branch-free polynomials and
rational approximations, so LLVM's loop vectoriser turns a loop over points into AVX code, 3 to 10 times faster
than the library calls; called once, they are as fast as the library. Accuracy: within 2 ulp (atan, log) and
1e-15 absolute (sin, cos on ``|x| < 100``), 1e-15 relative (tan, exp), checked against the library in the tests.

Sources: the rational approximations and the three-part pi/4 of the Cephes library (S. L. Moshier, *Methods and
Programs for Mathematical Functions*, 1989) for atan, sin, cos and exp; log as ``2 atanh((m - 1)/(m + 1))``
with the mantissa ``m`` in [sqrt(1/2), sqrt(2)] (series to 21st order, error below 1e-17). Arguments of
:func:`exp` are clamped to [-708, 709]; :func:`log` and :func:`power` take ``x >= 0``.
"""

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

#: No reassociation: the range reductions rely on the order of their subtractions.
JIT = {"cache": True, "error_model": "numpy", "fastmath": {"nsz", "arcp", "contract"}}

_ATAN_P = (-8.750608600031904122785e-1, -1.615753718733365076637e1, -7.500855792314704667340e1,
           -1.228866684490136173410e2, -6.485021904942025371773e1)  # fmt: skip
_ATAN_Q = (2.485846490142306297962e1, 1.650270098316988542046e2, 4.328810604912902668951e2,
           4.853903996359136964868e2, 1.945506571482613964425e2)  # fmt: skip
_TAN_3PI_8 = 2.41421356237309504880
_PI_4 = (7.85398125648498535156e-1, 3.77489470793079817668e-8, 2.69515142907905952645e-15)
_SIN = (1.58962301576546568060e-10, -2.50507477628578072866e-8, 2.75573136213857245213e-6,
        -1.98412698295895385996e-4, 8.33333333332211858878e-3, -1.66666666666666307295e-1)  # fmt: skip
_COS = (-1.13585365213876817300e-11, 2.08757008419747316778e-9, -2.75573141792967388112e-7,
        2.48015872888517045348e-5, -1.38888888888730564116e-3, 4.16666666666665929218e-2)  # fmt: skip
_LN2 = (6.93145751953125e-1, 1.42860682030941723212e-6)
_EXP_P = (1.26177193074810590878e-4, 3.02994407707441961300e-2, 9.99999999999999999910e-1)
_EXP_Q = (3.00198505138664455042e-6, 2.52448340349684104192e-3, 2.27265548208155028766e-1, 2.0)
_MANTISSA_BITS = 0xFFFFFFFFFFFFF
_ONE_BITS = 0x3FF0000000000000


@intrinsic
def _as_float(typingctx, bits):
    """The float64 whose bit pattern is the int64 ``bits``."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@intrinsic
def _as_bits(typingctx, x):
    """The bit pattern of the float64 ``x`` as an int64."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@njit(**JIT)
def atan(x):
    """Arc tangent [rad] of ``x``."""
    a = abs(x)
    big = a > _TAN_3PI_8
    middle = a > 0.66
    base = 0.5 * math.pi if big else (0.25 * math.pi if middle else 0.0)
    z = -1.0 / a if big else ((a - 1.0) / (a + 1.0) if middle else a)
    zz = z * z
    p = (((_ATAN_P[0] * zz + _ATAN_P[1]) * zz + _ATAN_P[2]) * zz + _ATAN_P[3]) * zz + _ATAN_P[4]
    q = ((((zz + _ATAN_Q[0]) * zz + _ATAN_Q[1]) * zz + _ATAN_Q[2]) * zz + _ATAN_Q[3]) * zz + _ATAN_Q[4]
    r = base + z + z * zz * p / q
    return r if x >= 0.0 else -r


@njit(**JIT)
def _octant(x):
    """Octant ``j`` (even) of ``|x|`` and sine and cosine of the remainder ``|x| - j pi/4``."""
    a = abs(x)
    j = np.int64(a * (4.0 / math.pi))
    j += j & 1
    y = float(j)
    z = ((a - y * _PI_4[0]) - y * _PI_4[1]) - y * _PI_4[2]
    zz = z * z
    s = ((((_SIN[0] * zz + _SIN[1]) * zz + _SIN[2]) * zz + _SIN[3]) * zz + _SIN[4]) * zz + _SIN[5]
    c = ((((_COS[0] * zz + _COS[1]) * zz + _COS[2]) * zz + _COS[3]) * zz + _COS[4]) * zz + _COS[5]
    return j, z + z * zz * s, 1.0 - 0.5 * zz + zz * zz * c


@njit(**JIT)
def sin(x):
    """Sine of ``x`` [rad]."""
    j, s, c = _octant(x)
    r = c if j & 2 else s
    return -r if ((j & 4) != 0) != (x < 0.0) else r


@njit(**JIT)
def cos(x):
    """Cosine of ``x`` [rad]."""
    j, s, c = _octant(x)
    r = s if j & 2 else c
    return -r if (j + 2) & 4 else r


@njit(**JIT)
def tan(x):
    """Tangent of ``x`` [rad]."""
    j, s, c = _octant(x)
    r = -c / s if j & 2 else s / c
    return -r if x < 0.0 else r


@njit(**JIT)
def exp(x):
    """``e**x`` for ``x`` in [-708, 709] (clamped)."""
    x = 709.0 if x > 709.0 else (-708.0 if x < -708.0 else x)
    n = math.floor(x * (1.0 / math.log(2.0)) + 0.5)
    r = (x - n * _LN2[0]) - n * _LN2[1]
    rr = r * r
    p = r * ((_EXP_P[0] * rr + _EXP_P[1]) * rr + _EXP_P[2])
    q = ((_EXP_Q[0] * rr + _EXP_Q[1]) * rr + _EXP_Q[2]) * rr + _EXP_Q[3]
    return (1.0 + 2.0 * p / (q - p)) * _as_float((np.int64(n) + 1023) << 52)


@njit(**JIT)
def log(x):
    """Natural logarithm of ``x >= 0`` (normal numbers; ``-inf`` at 0, NaN below 0)."""
    bits = _as_bits(x)
    m = _as_float((bits & _MANTISSA_BITS) | _ONE_BITS)  # x = m 2**e, m in [1, 2)
    e = float((bits >> 52) - 1023)
    high = m > math.sqrt(2.0)
    m = 0.5 * m if high else m
    e = e + 1.0 if high else e
    s = (m - 1.0) / (m + 1.0)
    ss = s * s
    t = 1.0 / 21.0
    for k in range(19, 2, -2):  # unrolled by the compiler: 2 s (1 + s^2/3 + s^4/5 + ...)
        t = t * ss + 1.0 / k
    r = e * math.log(2.0) + 2.0 * s * (1.0 + ss * t)
    special = -math.inf if x == 0.0 else (math.inf if x == math.inf else math.nan)
    return r if 0.0 < x < math.inf else special


@njit(inline="always", **JIT)
def power(x, y):
    """``x**y`` for ``x >= 0``."""
    r = exp(y * log(x))
    zero = 1.0 if y == 0.0 else (0.0 if y > 0.0 else math.inf)
    return r if x > 0.0 else zero
