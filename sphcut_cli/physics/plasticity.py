"""Johnson–Cook flow stress and the radial return that keeps the stress on its yield surface."""
import math

from numba import njit


RETURN_NORMS = ("correct", "reference_solver")


def make_plasticity(F, deviator_norm, return_norm="correct"):
    """Johnson–Cook flow stress and its radial return for one float type.

    return_norm "correct" returns onto ‖S‖ = √(S:S), the von Mises surface. "reference_solver" is
    a reproduction switch, and wrong: it returns onto √(Sxx² + Syy² + Szz² + Sxy²), without the
    factor 2 on Sxy², as the open solver behind the paper does (method.md §2), so that
    its published forces can be reproduced; after such a return σ_vm = √2 σ_y in pure shear.
    """
    if return_norm not in RETURN_NORMS:
        raise ValueError(f"return_norm: {return_norm!r} is not one of {RETURN_NORMS}")
    reference = return_norm == "reference_solver"
    zero, one, two = F(0.0), F(1.0), F(2.0)
    s23 = F(math.sqrt(2.0 / 3.0))
    s32 = F(math.sqrt(1.5))
    half, tiny = F(0.5), F(1e-30)

    @njit(inline="always", cache=True)
    def homologous_temperature(T, T_ref, T_melt):
        """Eq. (8): θ = (T − Tr)/(Tm − Tr), clamped to [0, 1] [-].

        T, T_ref, T_melt [K]. The clamp keeps θ^m real below Tr and σ_y ≥ 0 above Tm.
        """
        return min(max((T - T_ref) / (T_melt - T_ref), zero), one)

    @njit(inline="always", cache=True)
    def rate_factor(rate, rate0, C):
        """Eq. (8) rate term, regularised: R = 1 + C ln(1 + ε̇/ε̇0) [-].

        rate, rate0 [1/s]. Smooth and equal to 1 at rest; differs from 1 + C ln(ε̇/ε̇0) by < C ε̇0/ε̇.
        """
        if rate == zero:   # at rest (every yield check): 1 exactly, without the logarithm
            return one
        return one + C * math.log(one + rate / rate0)

    @njit(inline="always", cache=True)
    def flow_stress(jc, eps, rate, T):
        """Eq. (8): Johnson–Cook flow stress σ_y = (A + B ε̄ⁿ)(1 + C ln ε̇*)(1 − θᵐ) [Pa].

        jc = (A [Pa], B [Pa], C, m, n, ε̇0 [1/s], Tr [K], Tm [K]); eps [-], rate [1/s], T [K].
        """
        A, B, C, m, n, rate0, T_ref, T_melt = jc
        theta = homologous_temperature(T, T_ref, T_melt)
        # 0ⁿ = 0 without a power: a body's unstrained, unheated particles are most of it, and
        # each is checked for yield every step
        hard = A + B * eps ** n if eps > zero else A
        soft = one - theta ** m if theta > zero else one
        return hard * rate_factor(rate, rate0, C) * soft

    @njit(inline="always", cache=True)
    def flow_stress_slope(jc, eps, rate, T, dt):
        """Eq. (8) derivative: dσ_y/dΔε̄ along a return with ε̇ = Δε̄/dt [Pa].

        jc as flow_stress; eps [-], rate [1/s], T [K], dt [s]. ε̄ floored at tiny to keep ε̄^(n−1) finite.
        """
        A, B, C, m, n, rate0, T_ref, T_melt = jc
        theta = homologous_temperature(T, T_ref, T_melt)
        soft = one - theta ** m
        e = max(eps, tiny)
        hard = A + B * e ** n
        dhard = n * B * e ** (n - one)
        R = rate_factor(rate, rate0, C)
        dR = C / (rate0 + rate) / dt
        return (dhard * R + hard * dR) * soft

    @njit(inline="always", cache=True)
    def hardening_and_slope(jc, eps, rate, dt):
        """Eq. (8) without its thermal factor: (A + B ε̄ⁿ)(1 + C ln(1 + ε̇/ε̇0)) and its
        derivative along a return with ε̇ = Δε̄/dt [Pa]; one power and one logarithm.

        jc as flow_stress; eps [-], rate [1/s], dt [s]. ε̄ floored at tiny (ε̄^(n−1) finite).
        """
        A, B, C, m, n, rate0, T_ref, T_melt = jc
        e = max(eps, tiny)
        en = e ** n
        hard = A + B * en
        R = rate_factor(rate, rate0, C)
        return hard * R, n * B * en / e * R + hard * C / (rate0 + rate) / dt

    @njit(inline="always", cache=True)
    def reference_solver_norm(sxx, sxy, syy, szz):
        """method.md §2: the reference solver's √(Sxx² + Syy² + Szz² + Sxy²) [Pa], wrong in shear.

        S deviatoric stress [Pa]. Only for the reproduction switch return_norm = "reference_solver".
        """
        return math.sqrt(sxx * sxx + syy * syy + szz * szz + sxy * sxy)

    returned_norm = reference_solver_norm if reference else deviator_norm

    @njit(inline="always", cache=True)
    def radial_return(jc, G, sxx, sxy, syy, szz, eps, T, dt, rtol, maxit, dl_start):
        """Eq. (8) radial return: solve g(Δλ) = ‖S_tr‖ − 2GΔλ − √⅔ σ_y(ε̄ + √⅔Δλ, √⅔Δλ/dt, T) = 0.

        G [Pa], S trial deviator [Pa], eps [-], T [K], dt [s]. Safeguarded Newton (analytic slope,
        bisection when a step leaves the bracket) in [0, the perfectly plastic Δλ] (σ_y grows
        with Δλ), from dl_start [-] where it lies inside the bracket (a flowing
        particle's last Δλ: a few iterations), else from the bracket's top; converged when
        |g| ≤ rtol ‖S_tr‖ or the bracket is below rtol of Δλ, at most maxit iterations; failing
        those, when the bracket's stress 2G(hi − lo) is below rtol ‖S_tr‖. Returns (sxx, sxy,
        syy, szz, Δε̄, σ_y, failed).
        The yield check is on the true von Mises stress; ‖·‖ is the build's return norm.
        """
        sy0 = flow_stress(jc, eps, zero, T)
        if s32 * deviator_norm(sxx, sxy, syy, szz) <= sy0:
            return sxx, sxy, syy, szz, zero, sy0, False
        norm = returned_norm(sxx, sxy, syy, szz)
        if s23 * sy0 >= norm:
            # only with the reference norm: yielding by von Mises, inside its own surface
            return sxx, sxy, syy, szz, zero, sy0, False
        lo = zero
        hi = (norm - s23 * sy0) / (two * G)
        dl = dl_start if zero < dl_start < hi else hi
        failed = True
        soft = one - homologous_temperature(T, jc[6], jc[7]) ** jc[3]   # T is held
        for _ in range(maxit):
            de = s23 * dl
            hr, dhr = hardening_and_slope(jc, eps + de, de / dt, dt)
            g = norm - two * G * dl - s23 * soft * hr
            if abs(g) <= rtol * norm:
                failed = False
                break
            if g > zero:
                lo = dl
            else:
                hi = dl
            slope = -two * G - s23 * s23 * soft * dhr
            step = -g / slope
            new = dl + step
            if new <= lo or new >= hi:
                new = half * (lo + hi)
            converged = abs(new - dl) <= rtol * new or hi - lo <= rtol * hi
            dl = new
            if converged:
                failed = False
                break
        de = s23 * dl
        sy = flow_stress(jc, eps + de, de / dt, T)
        if failed and two * G * (hi - lo) <= rtol * norm:
            # at first yield with n < 1 the root can lie decades below hi, where the hardening's
            # slope is unbounded, out of reach of any tolerance on Δλ: the bracket is closed
            # once the stress it leaves open, 2G (hi − lo), is within the tolerance, and σ_y,
            # too steep to be read at dl, is the returned stress's
            failed = False
            sy = s32 * (norm - two * G * dl)
        scale = one - two * G * dl / norm
        return sxx * scale, sxy * scale, syy * scale, szz * scale, de, sy, failed

    return homologous_temperature, rate_factor, flow_stress, flow_stress_slope, radial_return
