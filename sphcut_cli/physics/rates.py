"""The rates of the neighbour loops, written once for both engines: what a pair reads of each
particle (pair_view), one pair's terms in the sums of both its particles (pair_increments), and a
particle's rates from its sums (rates_from_sums).

Reads like the scheme: velocity gradient → continuity, momentum (stress, artificial viscosity,
artificial stress) → XSPH → heat conduction → Jaumann stress rate. How the sums are formed is each
engine's own: rates_i gathers over a particle's whole list (every pair evaluated from both sides,
each particle writing only its own rates: the GPU's way); the CPU evaluates each pair once and adds
it to both (engine.pair_sums, then rates_finish_i).
"""
import math

from numba import njit

from .layout import (
    CXA, CXB, CXC, CXX, CXY, CYA, CYB, CYC, CYX, CYY, DRHO, DSXX, DSXY, DSYY, DSZZ, DT,
    DVX, DVY, DWAS, DWVISC, DX, DY,
    FIXED_VELOCITY, FLAGS, FNX, FNY, FTX, FTY, GAX, GAY, IMAGE_GHOST, M, MAT, MAT_COND,
    MAT_CP, MAT_G, MAT_MECHANICAL, MINDIST, N_RATES, N_SUMS, RESTING, RHO,
    RXX, RXY, RYY, C, SUM_MIN_R2, SXX, SXY, SYY, SZZ, T, TCOND, TXX, TXY, TYY, VOL, VX, VY, X, Y,
)

# the entries of a pair_view that a pair with a thermal-only particle reads (ρ for the shared
# reciprocal, T, V, k): such a pair conducts heat and nothing else
THERMAL_VIEW = (4, 5, 7, 15)


# the entries of a pair_view that the kinematic terms read of a neighbour (v, ρ, m, V, whether
# it carries stress; the corrected gradient's rows after them where the build has it)
KINEMATIC_VIEW = (2, 3, 4, 6, 7, 16)


def make_rates_i(ph, options, terms="all"):
    """(rates_i, rates_finish_i, pair_constants, pair_view, pair_offset, pair_increments) for one
    build. terms "kinematic": the velocity gradient and the XSPH velocity alone (the symplectic
    Euler scheme's second evaluation), and rates_from_sums writes only the rates they give
    (dr/dt, dρ/dt, dS/dt), leaving the others of the first evaluation."""
    F = ph.F
    zero, half, one, four = F(0.0), F(0.5), F(1.0), F(4.0)
    big = F(1e30)
    kernel_pair, pair_reciprocals = ph.kernel_pair, ph.pair_reciprocals
    artificial_viscosity, xsph_weight = ph.artificial_viscosity, ph.xsph_weight
    as_weight = ph.shifted_pair_weight if options.shifted_artificial_stress else ph.pair_weight
    pair_conductivity, pair_heat_flux = ph.pair_conductivity, ph.pair_heat_flux
    jaumann_rate = ph.jaumann_rate
    CORRECT = options.gradient_correction
    MECH, COND, AS = options.mechanics, options.conduction, options.artificial_stress
    GHOSTS = options.mirror_ghosts   # conduction reads aux[TCOND] (set by ghost_i), else s[T]
    IMAGES = options.image_ghosts    # a clamp held by images: its particles carry no stress
    BOOKS = options.energy_books
    KINEMATIC = terms == "kinematic"
    # the penalty's force of the last contact acts in this step; the kinematic contact's impulse
    # acted within its own step (physics.contact_update)
    PENDING_CONTACT = options.contact_method == "penalty"

    @njit(inline="always", cache=True)
    def pair_constants(num):
        """method.md §1: the numerics a pair reads, (h, 1/h, (2h)², α, β, 1/W(Δp), n, ε_XSPH)
        [SI]."""
        nm = num[0]
        h = F(nm.h)
        return (h, one / h, four * h * h, F(nm.viscosity_alpha), F(nm.viscosity_beta),
                one / F(nm.kernel_at_dx), F(nm.stress_exponent), F(nm.xsph))

    @njit(inline="always", cache=True)
    def pair_view(i, s, aux, iv, mat):
        """method.md §1: what a pair reads of particle i: x, y, vx, vy (float64), ρ, T, m,
        V = m/ρ, c, the stress over ρ² (S − pI)/ρ², the artificial stress R, k, whether it carries
        stress, and the rows of its corrected gradient (zero without the correction) [SI].

        Positions, velocities and accumulated state are float64; with precision = "float32" the
        pair arithmetic runs in F on differences taken in float64, which keeps the round-off of
        two nearby large coordinates out of float32.
        """
        mi = iv[MAT, i]
        Ti = F(aux[TCOND, i]) if GHOSTS else F(s[T, i])
        return (s[X, i], s[Y, i], s[VX, i], s[VY, i], F(s[RHO, i]), Ti, F(s[M, i]),
                F(aux[VOL, i]), F(aux[C, i]), F(aux[TXX, i]), F(aux[TXY, i]), F(aux[TYY, i]),
                F(aux[RXX, i]), F(aux[RXY, i]), F(aux[RYY, i]), F(mat[mi, MAT_COND]),
                mat[mi, MAT_MECHANICAL] > half,
                F(aux[CXX, i]) if CORRECT else zero, F(aux[CXY, i]) if CORRECT else zero,
                F(aux[CYX, i]) if CORRECT else zero, F(aux[CYY, i]) if CORRECT else zero,
                F(aux[CXA, i]) if CORRECT else zero, F(aux[CXB, i]) if CORRECT else zero,
                F(aux[CXC, i]) if CORRECT else zero, F(aux[CYA, i]) if CORRECT else zero,
                F(aux[CYB, i]) if CORRECT else zero, F(aux[CYC, i]) if CORRECT else zero)

    @njit(inline="always", cache=True)
    def pair_offset(xi, yi, s, j):
        """method.md §1: r_ij = x_i − x_j and r² of particle i (at xi, yi) and j, in F from the
        float64 positions [m, m²]."""
        dx = F(xi - s[X, j])
        dy = F(yi - s[Y, j])
        return dx, dy, dx * dx + dy * dy

    @njit(inline="always", cache=True)
    def pair_increments(a, b, dx, dy, r2, pc):
        """Eqs. (13)–(16): one pair's terms in the sums of both its particles, a and b (their
        pair_view), at r_ab = (dx, dy) = x_a − x_b, r2 = |r_ab|² < (2h)²; pc: pair_constants.

        Returns (to a, to b), each (L_xx, L_xy, L_yx, L_yy [1/s], a_x, a_y [m/s²], the XSPH
        velocity [m/s], ρc dT/dt [W/m³], the viscous and artificial-stress power sums [W/kg]):
        L = Σ V (v_b − v_a) ⊗ ĝ, a = Σ m (…)·ĝ, ĝ each side's own gradient. The pair's forces
        are equal and opposite (m_a a_a = −m_b a_b), its heat flux too.
        """
        h, inv_h, _, alpha, beta, inv_w_dx, as_n, xsph = pc
        (xa, ya, vxa, vya, rho_a, T_a, m_a, V_a, c_a, txx_a, txy_a, tyy_a, rxx_a, rxy_a, ryy_a,
         k_a, mech_a, cxx_a, cxy_a, cyx_a, cyy_a, cxa_a, cxb_a, cxc_a, cya_a, cyb_a, cyc_a) = a
        (xb, yb, vxb, vyb, rho_b, T_b, m_b, V_b, c_b, txx_b, txy_b, tyy_b, rxx_b, rxy_b, ryy_b,
         k_b, mech_b, cxx_b, cxy_b, cyx_b, cyy_b, cxa_b, cxb_b, cxc_b, cya_b, cyb_b, cyc_b) = b
        r = math.sqrt(r2)
        inv_r, inv_den, inv_rho_bar = pair_reciprocals(r, r2, h, rho_a, rho_b)
        w, dw = kernel_pair(r, inv_r, inv_h)
        gx = dw * dx       # ∇_a W_ab
        gy = dw * dy
        heat_a = heat_b = zero
        if COND and not KINEMATIC:
            k_ab = pair_conductivity(k_a, k_b)
            rg = dx * gx + dy * gy
            heat_a = pair_heat_flux(k_ab, T_a, T_b, rg, V_b, inv_den)
            heat_b = pair_heat_flux(k_ab, T_b, T_a, rg, V_a, inv_den)
        lxx = lxy = lyx = lyy = ax = ay = xsx = xsy = visc = work = zero
        jxx = jxy = jyx = jyy = xbx = xby = zero
        if MECH and mech_a and mech_b:
            if CORRECT:
                # side a: ĝ_ab = (W/h) C_a p(Δ); side b: −ĝ_ba, where p(−Δ) flips the linear
                # part only (Bonet & Lok 1999: each side's stress on its own gradient, the pair
                # forces stay equal and opposite)
                wh = w * inv_h
                px, py = -dx * inv_h, -dy * inv_h
                pa, pb, pq = half * px * px, px * py, half * py * py
                gax = wh * (cxx_a * px + cxy_a * py + cxa_a * pa + cxb_a * pb + cxc_a * pq)
                gay = wh * (cyx_a * px + cyy_a * py + cya_a * pa + cyb_a * pb + cyc_a * pq)
                gbx = wh * (cxx_b * px + cxy_b * py - cxa_b * pa - cxb_b * pb - cxc_b * pq)
                gby = wh * (cyx_b * px + cyy_b * py - cya_b * pa - cyb_b * pb - cyc_b * pq)
            else:
                gax = gbx = gx
                gay = gby = gy
            dvx = F(vxb - vxa)
            dvy = F(vyb - vya)
            # a's velocity gradient on ĝ_ab, b's on ĝ_ba: (v_a − v_b) ⊗ ĝ_ba = dv ⊗ (−ĝ_ba)
            lxx, lxy, lyx, lyy = dvx * gax, dvx * gay, dvy * gax, dvy * gay
            jxx, jxy, jyx, jyy = dvx * gbx, dvx * gby, dvy * gbx, dvy * gby
            pij = zero if KINEMATIC else artificial_viscosity(
                -(dvx * dx + dvy * dy), inv_den, h, c_a, c_b, inv_rho_bar, alpha, beta)
            if not KINEMATIC:   # the forces and their books (not in the kinematic walk)
                if BOOKS:
                    visc = pij * (dvx * gx + dvy * gy)
                fn = as_weight(w, inv_w_dx, as_n) if AS else zero
                if CORRECT:
                    # the artificial stress, a stress, on each side's own gradient too
                    uxx_a, uxy_a = txx_a + fn * rxx_a, txy_a + fn * rxy_a
                    uyy_a = tyy_a + fn * ryy_a
                    uxx_b, uxy_b = txx_b + fn * rxx_b, txy_b + fn * rxy_b
                    uyy_b = tyy_b + fn * ryy_b
                    if AS and BOOKS:
                        work = fn * (
                            (rxx_a * gax + rxy_a * gay + rxx_b * gbx + rxy_b * gby) * dvx
                            + (rxy_a * gax + ryy_a * gay + rxy_b * gbx + ryy_b * gby) * dvy)
                    ax = uxx_a * gax + uxy_a * gay + uxx_b * gbx + uxy_b * gby - pij * gx
                    ay = uxy_a * gax + uyy_a * gay + uxy_b * gbx + uyy_b * gby - pij * gy
                else:
                    sxx = txx_a + txx_b - pij
                    sxy = txy_a + txy_b
                    syy = tyy_a + tyy_b - pij
                    if AS:
                        qxx = fn * (rxx_a + rxx_b)
                        qxy = fn * (rxy_a + rxy_b)
                        qyy = fn * (ryy_a + ryy_b)
                        sxx += qxx
                        sxy += qxy
                        syy += qyy
                        if BOOKS:
                            work = (qxx * gx + qxy * gy) * dvx + (qxy * gx + qyy * gy) * dvy
                    ax = sxx * gx + sxy * gy
                    ay = sxy * gx + syy * gy
            xw_a = xsph_weight(m_b, w, xsph, inv_rho_bar)
            xw_b = xsph_weight(m_a, w, xsph, inv_rho_bar)
            xsx, xsy, xbx, xby = xw_a * dvx, xw_a * dvy, -xw_b * dvx, -xw_b * dvy
        to_a = (V_b * lxx, V_b * lxy, V_b * lyx, V_b * lyy, m_b * ax, m_b * ay,
                xsx, xsy, heat_a, m_b * visc, m_b * work)
        to_b = (V_a * jxx, V_a * jxy, V_a * jyx, V_a * jyy, -m_a * ax, -m_a * ay,
                xbx, xby, heat_b, m_a * visc, m_a * work)
        return to_a, to_b

    @njit(inline="always", cache=True)
    def rates_from_sums(i, lxx, lxy, lyx, lyy, ax, ay, xsx, xsy, heat, visc, work_as, mind2,
                        s, aux, cont, iv, mat, d):
        """Eqs. (13)–(16) of particle i from its pair sums (pair_increments): dρ/dt, dv/dt with
        the contact force, dr/dt (XSPH), dS/dt (Jaumann), dT/dt, and its half of its pairs'
        viscous dissipation and artificial-stress power, −½ m_i Σ_j a_ij·(v_j − v_i) [SI]
        (terms "kinematic": dr/dt, dρ/dt and dS/dt alone). A particle kept at rest
        (layout.RESTING) has no rates, and no neighbour distance taken."""
        flags = iv[FLAGS, i]
        if flags & RESTING:
            if not KINEMATIC:
                aux[MINDIST, i] = math.sqrt(big)
                for f in range(N_RATES):
                    d[f, i] = zero
            return
        if not KINEMATIC:
            aux[MINDIST, i] = math.sqrt(mind2)
            if flags & IMAGE_GHOST:   # its partner takes this over (ghosts.image_reaction_i)
                aux[GAX, i] = ax
                aux[GAY, i] = ay
        vxi, vyi = s[VX, i], s[VY, i]
        if flags & FIXED_VELOCITY:
            d[DX, i] = zero
            d[DY, i] = zero
            if not KINEMATIC:
                d[DVX, i] = zero
                d[DVY, i] = zero
        else:
            mass_i = s[M, i]
            d[DX, i] = vxi + xsx
            d[DY, i] = vyi + xsy
            if not KINEMATIC:
                if PENDING_CONTACT:
                    ax += (cont[FNX, i] + cont[FTX, i]) / mass_i
                    ay += (cont[FNY, i] + cont[FTY, i]) / mass_i
                d[DVX, i] = ax
                d[DVY, i] = ay
        mi = iv[MAT, i]
        rhoi = F(s[RHO, i])
        rigid = IMAGES and (flags & FIXED_VELOCITY) != 0   # the clamp: no strain energy
        d[DRHO, i] = zero if rigid else -rhoi * (lxx + lyy)
        if MECH and mat[mi, MAT_MECHANICAL] > half and not rigid:
            dsxx, dsxy, dsyy, dszz = jaumann_rate(mat[mi, MAT_G], lxx, lxy, lyx, lyy,
                                                  s[SXX, i], s[SXY, i], s[SYY, i], s[SZZ, i])
        else:
            dsxx = dsxy = dsyy = dszz = zero
        d[DSXX, i] = dsxx
        d[DSXY, i] = dsxy
        d[DSYY, i] = dsyy
        d[DSZZ, i] = dszz
        if KINEMATIC:
            return
        d[DT, i] = heat / (rhoi * F(mat[mi, MAT_CP]))   # a held particle's: QHELD (correct_i)
        d[DWVISC, i] = -half * s[M, i] * visc   # v_ij = v_i − v_j = −(dvx, dvy)
        d[DWAS, i] = -half * s[M, i] * work_as

    @njit(inline="always", cache=True)
    def rates_i(i, s, aux, cont, iv, nstart, nlist, mat, num, d):
        """Eqs. (13)–(16) of particle i, gathered over its whole list (each pair evaluated from
        both sides; every particle writes only its own rates).

        s, aux, cont, iv: particle arrays [field, particle]; nstart, nlist: the neighbour
        list (physics.stencil); mat: material table; num: the numerics record (records.NUMERICS);
        d: rates out [SI units].
        """
        pc = pair_constants(num)
        r2max = pc[2]
        a = pair_view(i, s, aux, iv, mat)
        xi, yi = a[0], a[1]
        lxx = lxy = lyx = lyy = ax = ay = xsx = xsy = heat = visc = work_as = zero
        mind2 = big
        # a particle kept at rest needs no sums (rates_from_sums gives it none)
        end = nstart[i] if iv[FLAGS, i] & RESTING else nstart[i + 1]
        for k in range(nstart[i], end):
            j = nlist[k]
            dx, dy, r2 = pair_offset(xi, yi, s, j)
            if r2 >= r2max:
                continue
            mind2 = min(mind2, r2)
            inc = pair_increments(a, pair_view(j, s, aux, iv, mat), dx, dy, r2, pc)[0]
            lxx += inc[0]
            lxy += inc[1]
            lyx += inc[2]
            lyy += inc[3]
            ax += inc[4]
            ay += inc[5]
            xsx += inc[6]
            xsy += inc[7]
            heat += inc[8]
            visc += inc[9]
            work_as += inc[10]
        rates_from_sums(i, lxx, lxy, lyx, lyy, ax, ay, xsx, xsy, heat, visc, work_as, mind2,
                        s, aux, cont, iv, mat, d)

    @njit(inline="always", cache=True)
    def rates_finish_i(i, acc, s, aux, cont, iv, mat, d):
        """Eqs. (13)–(16) of particle i (rates_from_sums) from the sums the CPU's pair loop left
        in acc[chunk, particle, sum] (physics.layout, N_SUMS), added chunk by chunk in order;
        leaves acc zeroed (the smallest r² at 1e30 [m²]) for the next step."""
        lxx = lxy = lyx = lyy = ax = ay = xsx = xsy = heat = visc = work_as = zero
        mind2 = big
        for c in range(acc.shape[0]):
            lxx += F(acc[c, i, 0])
            lxy += F(acc[c, i, 1])
            lyx += F(acc[c, i, 2])
            lyy += F(acc[c, i, 3])
            ax += F(acc[c, i, 4])
            ay += F(acc[c, i, 5])
            xsx += F(acc[c, i, 6])
            xsy += F(acc[c, i, 7])
            heat += F(acc[c, i, 8])
            visc += F(acc[c, i, 9])
            work_as += F(acc[c, i, 10])
            mind2 = min(mind2, F(acc[c, i, SUM_MIN_R2]))
            for f in range(N_SUMS - 1):
                acc[c, i, f] = zero
            acc[c, i, SUM_MIN_R2] = big
        rates_from_sums(i, lxx, lxy, lyx, lyy, ax, ay, xsx, xsy, heat, visc, work_as, mind2,
                        s, aux, cont, iv, mat, d)

    return rates_i, rates_finish_i, pair_constants, pair_view, pair_offset, pair_increments
