"""Eq. (17) errors and the cubic-spline error surface over the (μ0, q) grid (method.md §4).

δFc = |Fc,exp − Fc|/Fc,exp, δFt likewise, δF̂ = √(δFc² + δFt²). The surface δF̂(μ0, q) is a
bicubic interpolating spline of the grid samples, searched on a query grid of 50 points per
dimension and the best query point polished by a bounded minimiser on the same spline.
"""
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import RectBivariateSpline
from scipy.optimize import minimize

QUERY_POINTS = 50


def relative_errors(Fc, Ft, Fc_exp, Ft_exp):
    """Eq. (17): (δFc, δFt, δF̂) [-]."""
    dfc = np.abs(Fc_exp - np.asarray(Fc)) / Fc_exp
    dft = np.abs(Ft_exp - np.asarray(Ft)) / Ft_exp
    return dfc, dft, np.hypot(dfc, dft)


def spline(mu0, q, values):
    """Interpolating spline of values[i, j] at (mu0[i], q[j]); cubic where ≥ 4 points per axis."""
    kx, ky = min(3, len(mu0) - 1), min(3, len(q) - 1)
    return RectBivariateSpline(mu0, q, values, kx=kx, ky=ky, s=0)


@dataclass
class Optimum:
    mu0: float
    q: float
    err_F: float            # spline δF̂ at the optimum
    err_Fc: float           # from the splines of Fc and Ft at the optimum
    err_Ft: float
    Fc: float
    Ft: float
    sample_mu0: float       # best grid sample, for comparison
    sample_q: float
    sample_err_F: float


def fit_surface(mu0, q, Fc, Ft, Fc_exp, Ft_exp, query_points=QUERY_POINTS):
    """The optimum (μ0, q) of the spline error surface of grid forces Fc[i, j], Ft[i, j]."""
    mu0, q = np.asarray(mu0, float), np.asarray(q, float)
    Fc, Ft = np.asarray(Fc, float), np.asarray(Ft, float)
    if len(mu0) < 2 or len(q) < 2:
        raise ValueError("the grid needs at least 2 values of μ0 and of q")
    _, _, err = relative_errors(Fc, Ft, Fc_exp, Ft_exp)
    surface = spline(mu0, q, err)
    mq = np.linspace(mu0[0], mu0[-1], query_points)
    qq = np.linspace(q[0], q[-1], query_points)
    grid = surface(mq, qq)
    i, j = np.unravel_index(np.argmin(grid), grid.shape)
    res = minimize(lambda p: float(surface(p[0], p[1])[0, 0]), x0=[mq[i], qq[j]],
                   bounds=[(mu0[0], mu0[-1]), (q[0], q[-1])], method="L-BFGS-B")
    best = res.x if res.fun <= grid[i, j] else np.array([mq[i], qq[j]])
    fc = float(spline(mu0, q, Fc)(best[0], best[1])[0, 0])
    ft = float(spline(mu0, q, Ft)(best[0], best[1])[0, 0])
    dfc, dft, _ = relative_errors(fc, ft, Fc_exp, Ft_exp)
    si, sj = np.unravel_index(np.argmin(err), err.shape)
    return Optimum(float(best[0]), float(best[1]), float(surface(best[0], best[1])[0, 0]),
                   float(dfc), float(dft), fc, ft, float(mu0[si]), float(q[sj]),
                   float(err[si, sj])), surface
