"""Cubic B-spline: normalisation, support, derivative, and lattice consistency."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from sphcut_cli.physics.build import make_scalar_physics

ph = make_scalar_physics("float64")


@pytest.mark.parametrize("h", [1e-6, 1.5e-3, 2.0])
def test_kernel_integrates_to_one_in_2d(h):
    total, _ = quad(lambda r: ph.kernel_value(r, h) * 2 * math.pi * r, 0, 2 * h, points=[h])
    assert total == pytest.approx(1.0, rel=1e-10)


def test_kernel_vanishes_outside_support_and_is_continuous_at_q1():
    h = 1.0
    assert ph.kernel_value(2.0, h) == 0.0 and ph.kernel_derivative(2.0 + 1e-12, h) == 0.0
    assert ph.kernel_value(1 - 1e-12, h) == pytest.approx(ph.kernel_value(1 + 1e-12, h), abs=1e-9)


def test_outer_branch_is_cubic_not_sixth_power():
    # σ 0.25 (2 − q)³ at q = 1.5: 10/(7π) · 0.25 · 0.125 (the reference solver's bug gives 0.015625)
    assert ph.kernel_value(1.5, 1.0) == pytest.approx(10 / (7 * math.pi) * 0.25 * 0.125, rel=1e-14)


@pytest.mark.parametrize("q", [0.3, 0.9, 1.2, 1.7])
def test_derivative_matches_finite_difference(q):
    h, e = 0.7, 1e-6
    fd = (ph.kernel_value(q * h + e, h) - ph.kernel_value(q * h - e, h)) / (2 * e)
    assert ph.kernel_derivative(q * h, h) == pytest.approx(fd, rel=1e-7)


@pytest.mark.parametrize("q", [0.05, 0.5, 0.999, 1.001, 1.5, 1.99, 2.0, 2.5])
def test_the_pair_form_is_the_value_and_the_derivative_over_r(q):
    # by hand at q = 0.5, h = 1: W = σ (1 − 0.375 + 0.09375), (1/r) dW/dr = σ (−3 + 1.125)
    h = 0.7
    w, slope = ph.kernel_pair(q * h, 1 / (q * h), 1 / h)
    # r·(1/h) and r/h differ by an ulp of q, which (2 − q)³ amplifies by 3q/(2 − q): 7e-14 at
    # q = 1.99
    assert w == pytest.approx(ph.kernel_value(q * h, h), rel=1e-12, abs=1e-300)
    assert slope == pytest.approx(ph.kernel_derivative(q * h, h) / (q * h), rel=1e-12, abs=1e-300)
    sigma = 10 / (7 * math.pi)
    assert ph.kernel_pair(0.5, 2.0, 1.0) == pytest.approx((sigma * 0.71875, sigma * -1.875),
                                                          rel=1e-14)


@pytest.mark.parametrize("r, h, rho_i, rho_j", [(0.3, 0.7, 4430.0, 15250.0),
                                                (7.5e-6, 1.1e-5, 4430.0, 4430.0),
                                                (0.0, 2e-3, 1000.0, 1010.0)])
def test_one_division_gives_the_pair_reciprocals(r, h, rho_i, rho_j):
    inv_r, inv_den, inv_rho_bar = ph.pair_reciprocals(r, r * r, h, rho_i, rho_j)
    assert inv_r == pytest.approx(1 / r if r > 0 else 1 / h, rel=1e-15)
    assert inv_den == pytest.approx(1 / (r * r + 0.01 * h * h), rel=1e-15)
    assert inv_rho_bar == pytest.approx(2 / (rho_i + rho_j), rel=1e-15)


@pytest.mark.parametrize("h_over_dx", [1.3, 1.5, 2.0])
def test_gradient_moment_is_identity_on_a_lattice(h_over_dx):
    """Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij ≈ I (first-order consistency) in a full support."""
    dx, h = 1.0, h_over_dx
    g = np.arange(-4, 5) * dx
    X, Y = [a.ravel() for a in np.meshgrid(g, g)]
    A = np.zeros((2, 2))
    for xj, yj in zip(X, Y):
        r = math.hypot(xj, yj)
        if 0 < r < 2 * h:
            dw = ph.kernel_derivative(r, h) / r
            grad = np.array([-xj, -yj]) * dw  # ∇_i W_ij with x_i = 0
            A += dx * dx * np.outer([xj, yj], grad)
    assert A == pytest.approx(np.eye(2), abs=0.02)
