"""Per-particle time-integration bodies: predictor (with the EOS and artificial stress), kick and
corrector (with the Johnson–Cook return and plastic heat), for one of two schemes (method.md §6):

- the midpoint predictor–corrector, one rate evaluation per step: y½ = yⁿ + ½dt ẏ(prev),
  ẏ = f(y½), yⁿ⁺¹ = yⁿ + dt ẏ;
- the symplectic Euler scheme, two: vⁿ⁺¹ = vⁿ + dt a(yⁿ) (the kick), then the positions, density,
  stress and temperature yⁿ⁺¹ = yⁿ + dt ẏ(xⁿ, vⁿ⁺¹, Sⁿ, …); stable to ω dt < 2 undamped, where
  the predictor–corrector leaves its fastest modes to the artificial viscosity.
"""
import math

from numba import njit

from .layout import (
    C, DVX, DVY, EPS, EPSDOT, FIXED_TEMPERATURE, FLAGS, M, MAT, MAT_A, MAT_B, MAT_C, MAT_CHI,
    MAT_CP, MAT_EPS0, MAT_G, MAT_K, MAT_MJC, MAT_NJC, MAT_PLASTIC, MAT_RHO0, MAT_TM, MAT_TR,
    N_INTEGRATED, TXX, TXY, TYY, VOL, P, RETURN_MAPPING_FAILED, RHO, RXX, RXY, RYY,
    QHELD, RESTING, STATUS, SXX, SXY, SYY, SZZ, T, VX, VY, WPL, WAS, WRET, WVISC, DWAS, DWVISC,
)


def make_update_i(ph, options):
    F = ph.F
    zero, half, one, four = F(0.0), F(0.5), F(1.0), F(4.0)
    s32 = F(math.sqrt(1.5))   # Δλ = √(3/2) Δε̄: the last step's Δλ starts the return
    pressure, sound_speed = ph.pressure, ph.sound_speed
    artificial_stress, radial_return = ph.artificial_stress, ph.radial_return
    plastic_heating = ph.plastic_heating
    deviator_norm = ph.deviator_norm
    AS, PLASTIC, MECH = options.artificial_stress, options.plasticity, options.mechanics
    SYMPLECTIC = options.integrator == "symplectic_euler"

    @njit(inline="always", cache=True)
    def predict_i(i, s, s0, d, aux, iv, mat, num, dt):
        """method.md §1: midpoint predictor y½ = yⁿ + ½dt ẏ, then p (linear EOS), c and artificial stress R at y½.

        s: state, s0: saved yⁿ, d: last rates, aux: out (p, c, R, and the pair terms V = m/ρ,
        (S − p I)/ρ²) [SI]; dt [s]. The symplectic Euler scheme saves yⁿ and takes them at yⁿ.
        A particle kept at rest (layout.RESTING) is not advanced; its pair terms are what its
        neighbours read.
        """
        if not iv[FLAGS, i] & RESTING:
            for f in range(N_INTEGRATED):
                s0[f, i] = s[f, i]
                if not SYMPLECTIC:
                    s[f, i] += half * dt * d[f, i]
            if iv[FLAGS, i] & FIXED_TEMPERATURE:
                s[T, i] = s0[T, i]
        m = iv[MAT, i]
        rho = s[RHO, i]
        p = pressure(rho, mat[m, MAT_RHO0], mat[m, MAT_K])
        aux[P, i] = p
        aux[C, i] = sound_speed(rho, mat[m, MAT_K])
        if AS and MECH:
            rxx, rxy, ryy = artificial_stress(s[SXX, i] - p, s[SXY, i], s[SYY, i] - p, rho,
                                              num[0].stress_epsilon)
        else:
            rxx = rxy = ryy = zero
        aux[RXX, i] = rxx
        aux[RXY, i] = rxy
        aux[RYY, i] = ryy
        ri2 = one / (rho * rho)
        aux[VOL, i] = s[M, i] / rho
        aux[TXX, i] = (s[SXX, i] - p) * ri2
        aux[TXY, i] = s[SXY, i] * ri2
        aux[TYY, i] = (s[SYY, i] - p) * ri2

    @njit(inline="always", cache=True)
    def kick_i(i, s, s0, d, iv, dt):
        """method.md §6: the symplectic Euler kick vⁿ⁺¹ = vⁿ + dt a(yⁿ), from the rates at yⁿ.

        s: state (out), s0: saved yⁿ, d: rates at yⁿ [SI]; dt [s]. A particle kept at rest
        (layout.RESTING) is left as it is.
        """
        if iv[FLAGS, i] & RESTING:
            return
        s[VX, i] = s0[VX, i] + dt * d[DVX, i]
        s[VY, i] = s0[VY, i] + dt * d[DVY, i]

    @njit(inline="always", cache=True)
    def correct_i(i, s, s0, d, iv, mat, num, dt):
        """method.md §1: corrector yⁿ⁺¹ = yⁿ + dt ẏ½, then Eq. (8) radial return and Eq. (7) plastic heat.

        s: state (out), s0: saved yⁿ, d: rates at y½ [SI]; dt [s]. In the symplectic Euler
        scheme d are the rates at (xⁿ, vⁿ⁺¹, Sⁿ, …) and the velocity is the kick's. A return that does not converge
        sets RETURN_MAPPING_FAILED in iv[STATUS, i] (reported by the health check). A held
        (fixed-temperature) particle keeps its T and books the heat it took in s[QHELD]. A
        particle kept at rest (layout.RESTING) is left as it is.
        """
        if iv[FLAGS, i] & RESTING:
            return
        for f in range(N_INTEGRATED):
            if not (SYMPLECTIC and (f == VX or f == VY)):
                s[f, i] = s0[f, i] + dt * d[f, i]
        s[WVISC, i] += dt * d[DWVISC, i]
        s[WAS, i] += dt * d[DWAS, i]
        m = iv[MAT, i]
        held = iv[FLAGS, i] & FIXED_TEMPERATURE
        if held:
            s[QHELD, i] += s[M, i] * mat[m, MAT_CP] * (s[T, i] - s0[T, i])
            s[T, i] = s0[T, i]
        if not (PLASTIC and MECH) or mat[m, MAT_PLASTIC] < half:
            return
        jc = (mat[m, MAT_A], mat[m, MAT_B], mat[m, MAT_C], mat[m, MAT_MJC], mat[m, MAT_NJC],
              mat[m, MAT_EPS0], mat[m, MAT_TR], mat[m, MAT_TM])
        sxx, sxy, syy, szz, de, sy, failed = radial_return(
            jc, mat[m, MAT_G], s[SXX, i], s[SXY, i], s[SYY, i], s[SZZ, i], s[EPS, i], s[T, i], dt,
            num[0].return_rtol, num[0].return_max_iterations, s32 * s[EPSDOT, i] * dt)
        if failed:
            iv[STATUS, i] |= RETURN_MAPPING_FAILED
        rho = s[RHO, i]
        if de > zero:   # the elastic energy the return removed, less what the plastic work books
            trial = deviator_norm(s[SXX, i], s[SXY, i], s[SYY, i], s[SZZ, i])
            final = deviator_norm(sxx, sxy, syy, szz)
            s[WRET, i] += ((trial * trial - final * final) / (four * mat[m, MAT_G]) - sy * de) \
                * s[M, i] / rho
        s[SXX, i] = sxx
        s[SXY, i] = sxy
        s[SYY, i] = syy
        s[SZZ, i] = szz
        s[EPS, i] += de
        s[EPSDOT, i] = de / dt
        s[WPL, i] += sy * de * s[M, i] / rho
        dT = plastic_heating(mat[m, MAT_CHI], sy, de, rho, mat[m, MAT_CP])
        if held:
            s[QHELD, i] += s[M, i] * mat[m, MAT_CP] * dT
        else:
            s[T, i] += dT

    return predict_i, kick_i, correct_i
