"""Eq. (17) errors and the cubic-spline error surface over the (μ0, q) grid (method.md §4).

δFc = |Fc,exp − Fc|/Fc,exp, δFt likewise, δF̂ = √(δFc² + δFt²). On a complete grid the surface
δF̂(μ0, q) is a bicubic interpolating spline of the samples (lower order where an axis has fewer
than 4 values); with points missing, a piecewise-cubic Clough–Tocher interpolant of the rest. It is
searched on a query grid of 50 points per dimension, as the paper does, and the best query point is
then polished by a bounded continuous minimiser on the same surface; both are reported, with the
surface's valley (the best μ0 at each query q).

Beside it, the weighted fit: χ² = Σ_k ((F_k(μ0, q) − F_k,exp)/σ_k)² over k = Fc, Ft, with F_k the
grid forces' response surface (a least-squares cubic, quadratic on small grids: response.py) and
σ_k² = (the runs' scatter about it)² + (the measurement's uncertainty)². Eq. (17) weighs the two
relative errors alike; χ² weighs each force by its own scatter (Fc on a coarse lattice scatters
between neighbouring runs about as much as it changes with μ0), and its region Δχ² ≤ 2.30 is the
68 % confidence region of two parameters.
"""
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CloughTocher2DInterpolator, RectBivariateSpline
from scipy.optimize import minimize, minimize_scalar

from .response import degree_for, response_surface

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


def interpolant(mu0, q, values, valid):
    """f(μ0, q) → value (scalars): the grid spline, or Clough–Tocher over the valid points."""
    if valid.all():
        s = spline(mu0, q, values)
        return lambda m, qq: float(s(m, qq)[0, 0])
    M, Q = np.meshgrid(mu0, q, indexing="ij")
    if len(set(M[valid])) < 2 or len(set(Q[valid])) < 2:
        raise ValueError("the grid points that have forces all share one μ0 or one q value: "
                         "no surface can be fitted")
    ct = CloughTocher2DInterpolator(np.column_stack([M[valid], Q[valid]]), values[valid])
    return lambda m, qq: float(ct(m, qq))


@dataclass
class Optimum:
    mu0: float              # continuous minimum of the surface
    q: float
    err_F: float            # surface δF̂ there
    err_Fc: float           # from the interpolated Fc and Ft there
    err_Ft: float
    Fc: float
    Ft: float
    query_mu0: float        # best point of the 50 × 50 query grid (the paper's answer)
    query_q: float
    query_err_F: float
    sample_mu0: float       # best simulated grid point
    sample_q: float
    sample_err_F: float
    interpolation: str
    warnings: list = field(default_factory=list)
    # what the forces' scatter leaves undecided: the query points whose δF̂ is within noise_err_F
    # of the minimum span these ranges (the whole grid axis: that constant is not identified)
    noise_err_F: float = 0.0
    mu0_interval: tuple = ()
    q_interval: tuple = ()
    # the weighted fit (module docstring); empty where the scatter cannot be estimated
    sigma_Fc: float = 0.0           # N/mm
    sigma_Ft: float = 0.0
    weighted_mu0: float = None
    weighted_q: float = None
    chi2_min: float = None
    weighted_mu0_interval: tuple = ()
    weighted_q_interval: tuple = ()
    weighted_model: str = ""        # the force model of the weighted fit
    # the surface's valley: [q, μ0 minimising δF̂ at that q, δF̂ there] at each query q, what the
    # forces say of μ0 where q is known or poorly identified
    mu0_given_q: list = field(default_factory=list)
    # the span of each force over the simulated points, [min, max] N/mm: where a measured force
    # lies outside it, no (μ0, q) of the grid reaches it (a warning says by how much)
    Fc_span: tuple = ()
    Ft_span: tuple = ()


def out_of_reach(name, values, measured):
    """A warning when the measured force lies outside the simulated span, else None."""
    low, high = float(np.min(values)), float(np.max(values))
    if low <= measured <= high:
        return None
    near, side = (high, "above the largest") if measured > high else (low, "below the smallest")
    return (f"{name}: the measured {measured:g} N/mm is {abs(measured - near):.3g} N/mm "
            f"({100 * abs(measured - near) / measured:.0f} %) {side} simulated on the grid "
            f"({low:.4g}–{high:.4g} N/mm): no (μ0, q) of the grid reaches it")


def force_scatter(mu0, q, F, valid):
    """RMS residual of the grid forces F about their response surface: their scatter about a
    smooth trend (same units as F); None where the grid is too small for one."""
    degree = degree_for(mu0, q, valid)
    return None if degree is None else response_surface(mu0, q, F, valid, degree)[1]


DELTA_CHI2_68 = 2.30   # Δχ² of the 68 % region for two parameters
CHI2_95 = 5.99         # χ² of two forces that a fitting model exceeds with 5 % probability


def _minimise(f, mq, qq):
    """(argmin, value, query values) of f on the query grid mq × qq, polished by L-BFGS-B."""
    grid = np.array([[f(a, b) for b in qq] for a in mq])
    grid = np.where(np.isfinite(grid), grid, np.inf)
    i, j = np.unravel_index(np.argmin(grid), grid.shape)
    res = minimize(lambda p: f(p[0], p[1]), x0=[mq[i], qq[j]],
                   bounds=[(mq[0], mq[-1]), (qq[0], qq[-1])], method="L-BFGS-B")
    best = res.x if np.isfinite(res.fun) and res.fun <= grid[i, j] else np.array([mq[i], qq[j]])
    return best, (i, j), grid


def valley(f, mq, qq, grid):
    """[q, μ0, f] of the minimum of f(·, q) at each query q: the best query μ0, polished by a
    bounded scalar minimiser between its query neighbours."""
    rows = []
    for j, qv in enumerate(qq):
        i = int(np.argmin(grid[:, j]))
        lo, hi = mq[max(i - 1, 0)], mq[min(i + 1, len(mq) - 1)]
        res = minimize_scalar(lambda m: f(m, qv), bounds=(lo, hi), method="bounded")
        m, v = (res.x, res.fun) if np.isfinite(res.fun) and res.fun <= grid[i, j] \
            else (mq[i], grid[i, j])
        rows.append([float(qv), float(m), float(v)])
    return rows


def _extent(mq, qq, inside):
    """(μ0 range, q range) of the query points marked inside, out to the first query point
    outside on each side (the region's edge lies between the two), within the grid."""
    def span(axis, marked):
        k = np.nonzero(marked)[0]
        return float(axis[max(k.min() - 1, 0)]), float(axis[min(k.max() + 1, len(axis) - 1)])
    return span(mq, inside.any(axis=1)), span(qq, inside.any(axis=0))


def weighted_fit(fc, ft, Fc_exp, Ft_exp, sigma_Fc, sigma_Ft, mq, qq):
    """(μ0, q, χ²_min, μ0 interval, q interval) of χ² on the force models fc, ft."""
    def chi2(m, qv):
        return ((fc(m, qv) - Fc_exp) / sigma_Fc) ** 2 + ((ft(m, qv) - Ft_exp) / sigma_Ft) ** 2
    best, (i, j), grid = _minimise(chi2, mq, qq)
    low = chi2(best[0], best[1])
    inside = grid <= low + DELTA_CHI2_68
    inside[i, j] = True   # a region narrower than the query spacing: its nearest query point
    m_int, q_int = _extent(mq, qq, inside)
    return float(best[0]), float(best[1]), float(low), m_int, q_int


def fit_surface(mu0, q, Fc, Ft, Fc_exp, Ft_exp, valid=None, query_points=QUERY_POINTS,
                uncertainty=(0.0, 0.0)):
    """The optimum (μ0, q) of the error surface of grid forces Fc[i, j], Ft[i, j]; valid[i, j]
    marks the points that have forces (default: all); uncertainty: the measured forces'
    standard uncertainties (N/mm), for the weighted fit."""
    mu0, q = np.asarray(mu0, float), np.asarray(q, float)
    Fc, Ft = np.asarray(Fc, float), np.asarray(Ft, float)
    valid = np.ones(Fc.shape, bool) if valid is None else np.asarray(valid, bool)
    if len(mu0) < 2 or len(q) < 2:
        raise ValueError("the grid needs at least 2 values of μ0 and of q")
    warnings = []
    if valid.all():
        kind = f"bicubic interpolating spline (orders {min(3, len(mu0) - 1)}, {min(3, len(q) - 1)})"
        if min(len(mu0), len(q)) < 4:
            warnings.append(f"grid {len(mu0)} × {len(q)} is smaller than 4 × 4: the spline "
                            f"falls back to a lower order along the short axis")
    else:
        if valid.sum() < 4:
            raise ValueError(f"only {valid.sum()} grid points have forces; need at least 4")
        kind = "Clough–Tocher piecewise cubic over the available points"
        warnings.append(f"{(~valid).sum()} grid point(s) excluded: the surface is a "
                        f"Clough–Tocher interpolant of the other {valid.sum()}")
    _, _, err = relative_errors(Fc, Ft, Fc_exp, Ft_exp)
    spans = tuple((float(F[valid].min()), float(F[valid].max())) for F in (Fc, Ft))
    warnings += [w for w in (out_of_reach(n, F[valid], e)
                             for n, F, e in (("Fc", Fc, Fc_exp), ("Ft", Ft, Ft_exp))) if w]
    surface = interpolant(mu0, q, np.where(valid, err, 0.0), valid)
    mq = np.linspace(mu0[0], mu0[-1], query_points)
    qq = np.linspace(q[0], q[-1], query_points)
    best, (i, j), grid = _minimise(surface, mq, qq)
    fc_of = interpolant(mu0, q, np.where(valid, Fc, 0.0), valid)
    ft_of = interpolant(mu0, q, np.where(valid, Ft, 0.0), valid)
    fc, ft = fc_of(best[0], best[1]), ft_of(best[0], best[1])
    dfc, dft, _ = relative_errors(fc, ft, Fc_exp, Ft_exp)
    masked = np.where(valid, err, np.inf)
    si, sj = np.unravel_index(np.argmin(masked), masked.shape)
    degree = degree_for(mu0, q, valid)
    noise, m_int, q_int, weighted, sigma = 0.0, (), (), (None, None, None, (), ()), (0.0, 0.0)
    model = ""
    if degree is None:
        warnings.append("too few grid points to estimate the force scatter (a quadratic "
                        "response surface needs 9, with 3 values of each constant): no "
                        "identified intervals and no weighted fit")
    else:
        (rc, sc), (rt, st) = (response_surface(mu0, q, F, valid, degree) for F in (Fc, Ft))
        model = (f"{'cubic' if degree == 3 else 'quadratic'} response surface, "
                 f"{(degree + 1) * (degree + 2) // 2} terms from {valid.sum()} points")
        noise = float(np.hypot(sc / Fc_exp, st / Ft_exp))   # δF̂ of one run, from the scatter
        m_int, q_int = _extent(mq, qq, grid <= grid[i, j] + noise)
        sigma = (float(np.hypot(sc, uncertainty[0])), float(np.hypot(st, uncertainty[1])))
        if min(sigma) > 0:
            weighted = weighted_fit(rc, rt, Fc_exp, Ft_exp, *sigma, mq, qq)
            if weighted[2] > CHI2_95:
                warnings.append(f"weighted fit: χ² = {weighted[2]:.3g} at its best point: no "
                                f"(μ0, q) on the grid reproduces the measured forces within "
                                f"their scatter, so its region only shows where the grid "
                                f"comes closest")
    return Optimum(float(best[0]), float(best[1]), surface(best[0], best[1]), float(dfc),
                   float(dft), fc, ft, float(mq[i]), float(qq[j]), float(grid[i, j]),
                   float(mu0[si]), float(q[sj]), float(err[si, sj]), kind, warnings,
                   noise, m_int, q_int, *sigma, *weighted, model,
                   valley(surface, mq, qq, grid), *spans), surface
