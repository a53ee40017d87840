"""Errors against answers from outside the code: the plate's thin-plate period, the heated face's
erf profile (Carslaw & Jaeger), and cutting forces against a reference run."""
import math

import numpy as np
from scipy.special import erf

from ..identify.surface import relative_errors
from ..scenes.plate import thin_plate_period


def zero_crossings(t, y):
    idx = np.nonzero(np.diff(np.sign(y)))[0]
    return np.array([t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i]) for i in idx])


def plate_period_error(case, history):
    """Relative error of the period measured from the tip's zero crossings against
    thin_plate_period (docs/validation.md, the plate)."""
    p, m = case.plate, case.plate.material
    theory = thin_plate_period(p.length_m, p.thickness_m, m.youngs_modulus_GPa * 1e9,
                               m.poisson_ratio, m.density_kg_m3)
    tc = zero_crossings(np.asarray(history["time"]), np.asarray(history["tip_y"]))
    if len(tc) == 0:
        return math.nan
    period = 2 * (tc[1] - tc[0]) if len(tc) > 1 else 2 * tc[0]
    return abs(period / theory - 1.0)


def heat_step_error(case, snapshot):
    """Relative L2 error of T against T_s + (T_i − T_s) erf(x/(2√(αt))) at the last snapshot."""
    t, f = snapshot
    h, m = case.heat, case.heat.material
    alpha = m.conductivity_W_per_mK / (m.density_kg_m3 * m.specific_heat_J_per_kgK)
    free = (f["x"] > 0) & (f["body"] >= 0)   # not the face layer, not the mirror ghosts
    Ts, Ti = h.face_temperature_K, h.initial_temperature_K
    exact = Ts + (Ti - Ts) * erf(f["x"][free] / (2 * math.sqrt(alpha * t)))
    return float(np.linalg.norm(f["T"][free] - exact) / np.linalg.norm(exact - Ti))


def force_error(forces, reference):
    """Eq. (17) with a reference run's steady forces in place of the experiment: (δF̂, δFc, δFt)."""
    dfc, dft, df = relative_errors(forces["Fc"], forces["Ft"], reference["Fc"], reference["Ft"])
    return float(df), float(dfc), float(dft)


def pareto_front(points):
    """Indices of the (cost, error) points no other point beats in both, by cost."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front
