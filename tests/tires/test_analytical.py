"""Fiala, brush, Dugoff, Gim and linear tires against their closed forms and each other's limits."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vdyn.errors import ParameterError
from vdyn.tires import Brush, Dugoff, Fiala, Gim, Linear

CA, CK, MU, A, FZ = 80000.0, 120000.0, 1.0, 0.08, 4000.0


def models():
    return {
        "linear": Linear(cornering_stiffness=CA, slip_stiffness=CK),
        "fiala": Fiala(cornering_stiffness=CA, slip_stiffness=CK, mu=MU, half_length=A),
        "dugoff": Dugoff(cornering_stiffness=CA, slip_stiffness=CK, mu=MU),
        "gim": Gim(cornering_stiffness=CA, slip_stiffness=CK, mu_x=MU, mu_y=MU, half_length=A),
    }


def test_fiala_pure_side_slip_is_the_cubic():
    tire = models()["fiala"]
    alpha = np.radians(np.linspace(-12, 12, 97))
    t = np.tan(alpha)
    cubic = -CA * t + CA**2 * np.abs(t) * t / (3 * MU * FZ) - CA**3 * t**3 / (27 * MU**2 * FZ**2)
    sliding = np.abs(t) >= 3 * MU * FZ / CA
    expected = np.where(sliding, -MU * FZ * np.sign(t), cubic)
    out = tire.evaluate(FZ, 0.0, alpha)
    np.testing.assert_allclose(out.fy, expected, rtol=1e-12, atol=1e-9)
    psi = np.minimum(CA * np.abs(t) / (3 * MU * FZ), 1)
    np.testing.assert_allclose(out.mz, MU * FZ * A * psi * (1 - psi) ** 3 * np.sign(t), rtol=1e-12, atol=1e-9)


def test_brush_equals_fiala_with_equal_stiffnesses():
    tread, a = 6.0e6, 0.07
    stiffness = 2 * tread * a**2
    brush = Brush(tread_stiffness=tread, half_length=a, mu=0.9)
    fiala = Fiala(cornering_stiffness=stiffness, slip_stiffness=stiffness, mu=0.9, half_length=a)
    kappa, alpha = np.meshgrid(np.linspace(-0.3, 0.3, 13), np.radians(np.linspace(-10, 10, 11)))
    b, f = brush.evaluate(FZ, kappa, alpha), fiala.evaluate(FZ, kappa, alpha)
    for field in ("fx", "fy", "mz"):
        np.testing.assert_allclose(getattr(b, field), getattr(f, field), rtol=1e-12, atol=1e-9)


def test_brush_pure_longitudinal_closed_form():
    """Pacejka (2012) 3.x: Fx = mu Fz (3 psi - 3 psi^2 + psi^3), psi = theta sigma_x, theta = 2 c_p a^2/(3 mu Fz)."""
    tread, a, mu = 6.0e6, 0.07, 0.9
    kappa = np.linspace(0.0, 0.3, 31)
    sigma = kappa / (1 + kappa)
    psi = np.minimum(2 * tread * a**2 * sigma / (3 * mu * FZ), 1)
    expected = mu * FZ * (3 * psi - 3 * psi**2 + psi**3)
    out = Brush(tread_stiffness=tread, half_length=a, mu=mu).evaluate(FZ, kappa, 0.0)
    np.testing.assert_allclose(out.fx, expected, rtol=1e-12, atol=1e-9)


def test_dugoff_closed_form():
    kappa, alpha = -0.08, math.radians(4)
    t = math.tan(alpha)
    lam = MU * FZ * (1 + kappa) / (2 * math.hypot(CK * kappa, CA * t))
    f = (2 - lam) * lam if lam < 1 else 1.0
    out = models()["dugoff"].evaluate(FZ, kappa, alpha)
    assert float(out.fx) == pytest.approx(CK * kappa / (1 + kappa) * f, rel=1e-12)
    assert float(out.fy) == pytest.approx(-CA * t / (1 + kappa) * f, rel=1e-12)


def test_dugoff_friction_falls_with_sliding_speed():
    slow = Dugoff(cornering_stiffness=CA, slip_stiffness=CK, mu=MU, friction_reduction=0.01)
    a = slow.evaluate(FZ, -0.5, 0.0, vx=5.0)
    b = slow.evaluate(FZ, -0.5, 0.0, vx=30.0)
    assert abs(float(b.fx)) < abs(float(a.fx))
    assert float(b.mu_x) == pytest.approx(MU * (1 - 0.01 * 30 * 0.5))


@pytest.mark.parametrize("name", ["fiala", "dugoff", "gim"])
@pytest.mark.parametrize(("kappa", "alpha"), [(1e-5, 0.0), (0.0, 1e-5), (-1e-5, 0.0), (0.0, -1e-5), (1e-5, 1e-5)])
def test_small_slip_equals_the_linear_model(name, kappa, alpha):
    reference = models()["linear"].evaluate(FZ, kappa, alpha)
    out = models()[name].evaluate(FZ, kappa, alpha)
    assert float(out.fx) == pytest.approx(float(reference.fx), rel=1e-3, abs=1e-9)
    assert float(out.fy) == pytest.approx(float(reference.fy), rel=1e-3, abs=1e-9)


@settings(max_examples=100, deadline=None)
@given(st.floats(-1.0, 3.0), st.floats(-1.2, 1.2), st.sampled_from(["fiala", "dugoff", "gim"]))
def test_friction_circle_holds(kappa, alpha, name):
    out = models()[name].evaluate(FZ, kappa, alpha)
    assert math.hypot(float(out.fx), float(out.fy)) <= MU * FZ * (1 + 1e-9)


def test_gim_friction_ellipse_and_offset_moment():
    tire = Gim(cornering_stiffness=CA, slip_stiffness=CK, mu_x=1.2, mu_y=0.8, half_length=A, lateral_stiffness=1e5)
    sliding_x = tire.evaluate(FZ, 2.0, 0.0)
    sliding_y = tire.evaluate(FZ, 0.0, 1.2)
    assert float(sliding_x.fx) == pytest.approx(1.2 * FZ)
    assert float(sliding_y.fy) == pytest.approx(-0.8 * FZ)
    combined = tire.evaluate(FZ, 0.05, 0.05)
    rigid = Gim(cornering_stiffness=CA, slip_stiffness=CK, mu_x=1.2, mu_y=0.8, half_length=A).evaluate(FZ, 0.05, 0.05)
    assert float(combined.mz - rigid.mz) == pytest.approx(-float(combined.fx * combined.fy) / 1e5)


def test_linear_saturation():
    tire = Linear(cornering_stiffness=CA, slip_stiffness=CK, mu=0.5)
    out = tire.evaluate(FZ, 0.2, 0.2)
    assert math.hypot(float(out.fx), float(out.fy)) == pytest.approx(0.5 * FZ)
    assert float(out.fx) / float(out.fy) == pytest.approx(-(CK * 0.2) / (CA * 0.2))


def test_parameters_are_validated():
    with pytest.raises(ParameterError, match="cornering_stiffness"):
        Fiala(cornering_stiffness=-1.0, slip_stiffness=CK, mu=MU)
    with pytest.raises(ParameterError, match="mu"):
        Dugoff(cornering_stiffness=CA, slip_stiffness=CK)


def test_cornering_stiffness_method():
    assert float(models()["fiala"].cornering_stiffness(FZ)) == pytest.approx(CA)
