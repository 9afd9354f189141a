"""The SIMD-friendly elementary functions (vdyn.vector_math) against the C library."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from vdyn import vector_math as vm

FUNCTIONS = {"atan": (vm.atan, math.atan), "sin": (vm.sin, math.sin), "cos": (vm.cos, math.cos),
             "tan": (vm.tan, math.tan), "exp": (vm.exp, math.exp), "log": (vm.log, math.log)}  # fmt: skip
ULP = 4.0


def _close(got, want, absolute=0.0):
    assert abs(got - want) <= ULP * np.spacing(abs(want)) + absolute, (got, want)


@settings(max_examples=300, deadline=None)
@given(st.floats(-1e6, 1e6))
def test_atan(x):
    _close(vm.atan(x), math.atan(x))


@settings(max_examples=300, deadline=None)
@given(st.floats(-100.0, 100.0))
def test_sin_cos_absolute(x):
    # near their zeros the reduced argument carries the absolute error of x - j pi/4
    _close(vm.sin(x), math.sin(x), 1e-15)
    _close(vm.cos(x), math.cos(x), 1e-15)


@settings(max_examples=300, deadline=None)
@given(st.floats(-1.5, 1.5))
def test_tan(x):
    _close(vm.tan(x), math.tan(x))


@settings(max_examples=300, deadline=None)
@given(st.floats(-700.0, 700.0))
def test_exp(x):
    _close(vm.exp(x), math.exp(x))


@settings(max_examples=300, deadline=None)
@given(st.floats(1e-300, 1e300), st.floats(-3.0, 3.0))
def test_log_and_power(x, y):
    _close(vm.log(x), math.log(x))
    exponent = abs(y * math.log(x))
    if exponent < 700.0:  # exp(y log x): the log's rounding grows with the exponent
        assert vm.power(x, y) == pytest.approx(x**y, rel=1e-15 * (2.0 + exponent))


def test_special_values():
    assert vm.atan(math.inf) == pytest.approx(math.pi / 2) and vm.atan(-math.inf) == pytest.approx(-math.pi / 2)
    assert vm.log(0.0) == -math.inf and vm.log(math.inf) == math.inf and math.isnan(vm.log(-1.0))
    assert vm.power(0.0, 0.0) == 1.0 and vm.power(0.0, 2.0) == 0.0 and vm.power(0.0, -1.0) == math.inf
    assert vm.power(2.0, 10.0) == pytest.approx(1024.0, rel=1e-15)
    for function, _ in FUNCTIONS.values():
        assert math.isnan(function(math.nan))


@njit(cache=True)
def _apply_all(x, out):
    for i in range(x.shape[0]):  # a loop LLVM vectorises
        out[0, i] = vm.atan(x[i])
        out[1, i] = vm.sin(x[i])
        out[2, i] = vm.cos(x[i])
        out[3, i] = vm.tan(x[i])
        out[4, i] = vm.exp(x[i])
        out[5, i] = vm.log(abs(x[i]))


def test_vectorised_loop_equals_numpy():
    x = np.random.default_rng(3).uniform(-1.5, 1.5, 1001)  # odd length: the loop's scalar tail runs too
    out = np.empty((6, x.size))
    _apply_all(x, out)
    expected = [np.arctan(x), np.sin(x), np.cos(x), np.tan(x), np.exp(x), np.log(np.abs(x))]
    for row, want in zip(out, expected, strict=True):
        np.testing.assert_allclose(row, want, rtol=1e-15, atol=1e-15)
