"""Response surfaces of the grid forces: least-squares polynomials in (μ0, q) (Box & Wilson 1951),
the smooth trend that the weighted fit matches to the measurement, and the runs' scatter about it.

An interpolating spline passes through every run's scatter, and with two forces that pin only a
curve of (μ0, q) that scatter decides where on the curve the fit lands. A cubic through a 4 × 4
grid keeps 6 of its 16 degrees of freedom for the scatter (identifiability test: on five synthetic
truths it recovers μ0 within 0.03 at 17 rows and 0.056 at 21, where the splines missed by up to
0.06 and 0.20; docs/validation.md)."""
import numpy as np

# exponents (i, j) of μ0^i q^j, all terms of total degree ≤ 2 and ≤ 3
TERMS = {2: [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]}
TERMS[3] = TERMS[2] + [(3, 0), (2, 1), (1, 2), (0, 3)]
SPARE = 3   # residual degrees of freedom a scatter estimate needs at least


def degree_for(mu0, q, valid):
    """The highest degree (3 or 2) the valid points of the grid determine with SPARE residual
    degrees of freedom; None where not even the quadratic is."""
    M, Q = np.meshgrid(mu0, q, indexing="ij")
    for degree in (3, 2):
        axes_ok = min(len(set(M[valid])), len(set(Q[valid]))) > degree
        if axes_ok and valid.sum() >= len(TERMS[degree]) + SPARE:
            return degree
    return None


def response_surface(mu0, q, F, valid, degree):
    """(f(μ0, q) → F, RMS residual) of the least-squares polynomial of total degree `degree`
    through the valid grid forces F[i, j] (same units as F)."""
    mu0, q = np.asarray(mu0, float), np.asarray(q, float)
    # scaled to [0, 1] on each axis, so that the normal equations stay well conditioned
    m_lo, m_span = mu0.min(), np.ptp(mu0)
    q_lo, q_span = q.min(), np.ptp(q)
    terms = TERMS[degree]

    def basis(m, qq):
        u, v = (np.asarray(m, float) - m_lo) / m_span, (np.asarray(qq, float) - q_lo) / q_span
        return np.stack([u ** i * v ** j for i, j in terms], -1)

    M, Q = np.meshgrid(mu0, q, indexing="ij")
    X, f = basis(M[valid], Q[valid]), np.asarray(F, float)[valid]
    coef, *_ = np.linalg.lstsq(X, f, rcond=None)
    r = f - X @ coef
    sigma = float(np.sqrt(r @ r / (len(f) - len(terms))))
    return (lambda m, qq: float(basis(m, qq) @ coef)), sigma
