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
from scipy.stats import chi2 as chi2_dist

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
    # each measured test: its forces measured and fitted (at the δF̂ optimum and, with the
    # weighted fit, at its optimum, with the pulls (F − F_exp)/σ), its σ and its grid's span
    tests: list = field(default_factory=list)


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


def weighted_fit(terms, mq, qq):
    """(μ0, q, χ²_min, μ0 interval, q interval) of χ² = Σ ((f(μ0, q) − F_exp)/σ)² over the
    (force model f, measured F_exp, σ) of terms."""
    def chi2(m, qv):
        return sum(((f(m, qv) - measured) / sigma) ** 2 for f, measured, sigma in terms)
    best, (i, j), grid = _minimise(chi2, mq, qq)
    low = chi2(best[0], best[1])
    inside = grid <= low + DELTA_CHI2_68
    inside[i, j] = True   # a region narrower than the query spacing: its nearest query point
    m_int, q_int = _extent(mq, qq, inside)
    return float(best[0]), float(best[1]), float(low), m_int, q_int


@dataclass(frozen=True)
class Measurement:
    """One measured test and the grid forces simulated at its conditions (N/mm)."""
    name: str
    Fc: np.ndarray          # [i, j] at (mu0[i], q[j])
    Ft: np.ndarray
    Fc_exp: float
    Ft_exp: float
    uncertainty: tuple = (0.0, 0.0)    # the measured forces' standard uncertainties


def fit_surface(mu0, q, Fc, Ft, Fc_exp, Ft_exp, valid=None, query_points=QUERY_POINTS,
                uncertainty=(0.0, 0.0)):
    """The optimum (μ0, q) of the error surface of grid forces Fc[i, j], Ft[i, j]; valid[i, j]
    marks the points that have forces (default: all); uncertainty: the measured forces'
    standard uncertainties (N/mm), for the weighted fit."""
    one = Measurement("", np.asarray(Fc, float), np.asarray(Ft, float), Fc_exp, Ft_exp,
                      tuple(uncertainty))
    return fit_measurements(mu0, q, [one], valid, query_points)


def fit_measurements(mu0, q, tests, valid=None, query_points=QUERY_POINTS):
    """The optimum (μ0, q) for several measured tests at once, each with its own grid forces.

    δF̂ of several tests is the root mean square of their Eq. (17) δF̂ (the paper's δF̂ for one:
    each test weighs alike, whatever its forces' size); χ² sums every test's two forces, each by
    its own σ. valid[i, j]: the points that have forces in every test (default: all)."""
    mu0, q = np.asarray(mu0, float), np.asarray(q, float)
    valid = np.ones(tests[0].Fc.shape, bool) if valid is None else np.asarray(valid, bool)
    if len(mu0) < 2 or len(q) < 2:
        raise ValueError("the grid needs at least 2 values of μ0 and of q")
    joint = len(tests) > 1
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
    errs = [relative_errors(t.Fc, t.Ft, t.Fc_exp, t.Ft_exp)[2] for t in tests]
    err = np.sqrt(np.mean(np.square(errs), axis=0)) if joint else errs[0]
    rows = [dict(name=t.name, Fc_exp=t.Fc_exp, Ft_exp=t.Ft_exp,
                 Fc_uncertainty=t.uncertainty[0], Ft_uncertainty=t.uncertainty[1],
                 Fc_span=(float(t.Fc[valid].min()), float(t.Fc[valid].max())),
                 Ft_span=(float(t.Ft[valid].min()), float(t.Ft[valid].max()))) for t in tests]
    for t in tests:
        for n, F, e in (("Fc", t.Fc, t.Fc_exp), ("Ft", t.Ft, t.Ft_exp)):
            w = out_of_reach(n, F[valid], e)
            if w:
                warnings.append(f"{t.name}: {w}" if joint else w)
    surface = interpolant(mu0, q, np.where(valid, err, 0.0), valid)
    mq = np.linspace(mu0[0], mu0[-1], query_points)
    qq = np.linspace(q[0], q[-1], query_points)
    best, (i, j), grid = _minimise(surface, mq, qq)
    for t, row in zip(tests, rows):
        fc = interpolant(mu0, q, np.where(valid, t.Fc, 0.0), valid)(best[0], best[1])
        ft = interpolant(mu0, q, np.where(valid, t.Ft, 0.0), valid)(best[0], best[1])
        dfc, dft, df = relative_errors(fc, ft, t.Fc_exp, t.Ft_exp)
        row.update(Fc=fc, Ft=ft, err_Fc=float(dfc), err_Ft=float(dft), err_F=float(df))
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
        model = (f"{'cubic' if degree == 3 else 'quadratic'} response surface, "
                 f"{(degree + 1) * (degree + 2) // 2} terms from {valid.sum()} points")
        terms, noises = [], []
        for t, row in zip(tests, rows):
            (rc, sc), (rt, st) = (response_surface(mu0, q, F, valid, degree) for F in (t.Fc, t.Ft))
            noises.append(np.hypot(sc / t.Fc_exp, st / t.Ft_exp))   # δF̂ of one run
            row.update(sigma_Fc=float(np.hypot(sc, t.uncertainty[0])),
                       sigma_Ft=float(np.hypot(st, t.uncertainty[1])), models=(rc, rt))
            terms += [(rc, t.Fc_exp, row["sigma_Fc"]), (rt, t.Ft_exp, row["sigma_Ft"])]
        noise = float(np.sqrt(np.mean(np.square(noises))) if joint else noises[0])
        m_int, q_int = _extent(mq, qq, grid <= grid[i, j] + noise)
        sigma = tuple(float(np.sqrt(np.mean([r[k] ** 2 for r in rows])) if joint else rows[0][k])
                      for k in ("sigma_Fc", "sigma_Ft"))
        if all(r[k] > 0 for r in rows for k in ("sigma_Fc", "sigma_Ft")):
            weighted = weighted_fit(terms, mq, qq)
            limit = CHI2_95 if not joint else float(chi2_dist.ppf(0.95, 2 * len(tests)))
            if weighted[2] > limit:
                warnings.append(f"weighted fit: χ² = {weighted[2]:.3g} at its best point: no "
                                f"(μ0, q) on the grid reproduces the measured forces within "
                                f"their scatter, so its region only shows where the grid "
                                f"comes closest")
    for row in rows:
        rc, rt = row.pop("models", (None, None))
        if rc is not None and weighted[0] is not None:
            wfc, wft = rc(weighted[0], weighted[1]), rt(weighted[0], weighted[1])
            row.update(weighted_Fc=wfc, weighted_Ft=wft,
                       pull_Fc=(wfc - row["Fc_exp"]) / row["sigma_Fc"],
                       pull_Ft=(wft - row["Ft_exp"]) / row["sigma_Ft"])
    if joint:   # the tests' root mean squares; each test's forces are in `tests`
        fc = ft = None
        dfc, dft = (float(np.sqrt(np.mean([r[k] ** 2 for r in rows])))
                    for k in ("err_Fc", "err_Ft"))
        spans = ((), ())
    else:
        r = rows[0]
        fc, ft, dfc, dft, spans = r["Fc"], r["Ft"], r["err_Fc"], r["err_Ft"], \
            (r["Fc_span"], r["Ft_span"])
    return Optimum(float(best[0]), float(best[1]), surface(best[0], best[1]), dfc,
                   dft, fc, ft, float(mq[i]), float(qq[j]), float(grid[i, j]),
                   float(mu0[si]), float(q[sj]), float(err[si, sj]), kind, warnings,
                   noise, m_int, q_int, *sigma, *weighted, model,
                   valley(surface, mq, qq, grid), *spans, tests=rows), surface
