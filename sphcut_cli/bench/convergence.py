"""Grid convergence of a steady force: observed order, Richardson extrapolation and its uncertainty.

The procedure is Celik et al. 2008 (J. Fluids Eng. 130, 078001, "Procedure for estimation and
reporting of uncertainty due to discretization in CFD applications"): the three finest spacings
h1 < h2 < h3 with values f1, f2, f3 give the apparent order p from

    p = |ln|ε32/ε21| + ln((r21^p − s)/(r32^p − s))| / ln r21,   ε21 = f2 − f1, ε32 = f3 − f2,
    r21 = h2/h1, r32 = h3/h2, s = sign(ε32/ε21),

solved by fixed-point iteration; then f_ext = (r21^p f1 − f2)/(r21^p − 1) and the fine-grid
convergence index GCI = 1.25 |f1 − f2|/|f1| / (r21^p − 1), an uncertainty band of about 95 %.
Where the differences change sign (s < 0, oscillatory), shrink faster under coarsening than any
positive order allows (they grow as the spacing falls), or p does not settle in (0, P_MAX], the
order is not asymptotic and no extrapolation is claimed: the finest value stands, with the spread
of the three as its uncertainty.
"""
import math
from dataclasses import dataclass

P_MAX = 6.0          # an apparent order above this says the differences are noise, not a trend
FACTOR_OF_SAFETY = 1.25


@dataclass
class Convergence:
    order: float            # apparent order p (nan where not asymptotic)
    extrapolated: float     # f_ext, or the finest value where not asymptotic
    uncertainty: float      # absolute: GCI × |f1|, or the three values' spread
    asymptotic: bool        # monotone differences and a settled order in (0, P_MAX]
    within_5_percent: list  # per spacing (finest first): |f − f_ext| ≤ 5 % of |f_ext|


def richardson(h, f, tol=1e-10, max_iter=200):
    """Celik et al. 2008 on the three finest of spacings h and values f (any order, ≥ 3)."""
    if len(h) != len(f) or len(h) < 3:
        raise ValueError("richardson: needs three or more (spacing, value) pairs")
    pairs = sorted(zip(h, f))
    (h1, f1), (h2, f2), (h3, f3) = pairs[:3]
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    spread = max(f1, f2, f3) - min(f1, f2, f3)
    p, ok = math.nan, e21 != 0 and e32 != 0 and e32 / e21 > 0
    if ok:
        s, p = 1.0, math.log(abs(e32 / e21)) / math.log(r21)
        for _ in range(max_iter):
            arg = (r21 ** p - s) / (r32 ** p - s) if p > 0 else 1.0
            new = abs(math.log(abs(e32 / e21)) + math.log(arg)) / math.log(r21)
            if abs(new - p) < tol:
                p = new
                break
            p = new
        # the absolute value above also "solves" differences that grow under refinement: keep p
        # only where f = f_ext + C h^p really gives the measured ratio of differences
        model = r21 ** p * (r32 ** p - 1.0) / (r21 ** p - 1.0) if p > 0 else math.nan
        ok = 0 < p <= P_MAX and abs(model - e32 / e21) <= 1e-6 * abs(e32 / e21)
    if ok:
        ext = (r21 ** p * f1 - f2) / (r21 ** p - 1)
        unc = FACTOR_OF_SAFETY * abs(f1 - f2) / (r21 ** p - 1)
    else:
        p, ext, unc = math.nan, f1, spread
    within = [abs(v - ext) <= 0.05 * abs(ext) for _, v in pairs]
    return Convergence(p, ext, unc, ok, within)


def first_within_5_percent(h, f, conv):
    """The coarsest spacing from which every finer value is within 5 % of f_ext (None if none)."""
    hs = [x for x, _ in sorted(zip(h, f))]
    coarsest = None
    for x, ok in zip(hs, conv.within_5_percent):
        if not ok:
            break
        coarsest = x
    return coarsest


NORMS = ("correct", "reference_solver")


def force_convergence(accuracy_rows, case):
    """Per return norm and force: the plain cut runs' (dx, F) and, from three or more, their
    Richardson extrapolation; the measured forces of the case beside them."""
    exp = case.experiment
    body = dict(measured=dict(Fc=exp.Fc_N_per_mm, Ft=exp.Ft_N_per_mm,
                              Fc_uncertainty=exp.Fc_uncertainty_N_per_mm,
                              Ft_uncertainty=exp.Ft_uncertainty_N_per_mm), norms={})
    for norm in NORMS:
        runs = sorted((r for r in accuracy_rows if r["group"] == "cut" and "dx_m" in r
                       and set(r["setting"]) <= {"rows", "return_norm"}
                       and r["setting"].get("return_norm", "correct") == norm
                       and r["status"] == "complete"), key=lambda r: r["dx_m"])
        if not runs:
            continue
        entry = dict(rows=[r["setting"]["rows"] for r in runs], dx_m=[r["dx_m"] for r in runs])
        for force in ("Fc", "Ft"):
            values = [r[force] for r in runs]
            out = dict(values=values, scatter=[r.get(f"{force}_scatter") for r in runs])
            if len(runs) >= 3:
                c = richardson(entry["dx_m"], values)
                coarsest = first_within_5_percent(entry["dx_m"], values, c)
                out.update(order=c.order, extrapolated=c.extrapolated,
                           uncertainty=c.uncertainty, asymptotic=c.asymptotic,
                           rows_within_5_percent=next((r for r, h in zip(entry["rows"],
                                                       entry["dx_m"]) if h == coarsest), None))
            entry[force] = out
        body["norms"][norm] = entry
    return body
