"""Artificial viscosity (Monaghan), artificial stress (Gray, Monaghan & Swift 2001) and its pair
weights, XSPH."""
import math

from numba import njit


def make_stabilisers(F):
    zero, half, one, two, four, c001 = F(0.0), F(0.5), F(1.0), F(2.0), F(4.0), F(0.01)

    @njit(inline="always", cache=True)
    def pair_reciprocals(r, r2, h, rho_i, rho_j):
        """Monaghan 1992: 1/r, 1/(r² + 0.01h²) (the regularised denominator of Monaghan's μ_ij and of
        Brookshaw's Laplacian, Eq. 15) and 1/ρ̄ = 2/(ρ_i + ρ_j), from one division [1/m, 1/m²,
        m³/kg]: the divider is the pair loop's bottleneck.

        r = √r2 ≥ 0 [m], h [m], rho [kg/m³]. At r = 0 (inv_r unused there: q < 1) 1/r is 1/h.
        """
        rr = r if r > zero else h
        den = r2 + c001 * h * h
        rho_sum = rho_i + rho_j
        inv = one / (rr * den * rho_sum)
        return inv * den * rho_sum, inv * rr * rho_sum, two * inv * rr * den

    @njit(inline="always", cache=True)
    def artificial_viscosity(vr, inv_den, h, c_i, c_j, inv_rho_bar, alpha, beta):
        """Monaghan 1992: Π_ij = (−α c̄ μ_ij + β μ_ij²)/ρ̄, μ_ij = h v_ij·r_ij/(r² + 0.01h²) [m⁵/(kg s²)].

        vr = v_ij·r_ij [m²/s], inv_den = 1/(r² + 0.01h²) [1/m²], h [m], c [m/s],
        inv_rho_bar = 1/ρ̄ = 2/(ρ_i + ρ_j) [m³/kg]; zero for separating pairs.
        """
        if vr >= zero:
            return zero
        mu = h * vr * inv_den
        return (-alpha * half * (c_i + c_j) * mu + beta * mu * mu) * inv_rho_bar

    @njit(inline="always", cache=True)
    def artificial_stress(sxx, sxy, syy, rho, eps):
        """Gray 2001: R = −ε σ'/ρ² on tensile principal stresses, rotated back [Pa m⁶/kg²].

        sxx, sxy, syy total in-plane Cauchy stress [Pa]; rho [kg/m³]; eps [-]. Returns (Rxx, Rxy, Ryy).
        """
        mean, dev = half * (sxx + syy), half * (sxx - syy)
        rad = math.sqrt(dev * dev + sxy * sxy)
        s1, s2 = mean + rad, mean - rad          # the principal stresses
        if s1 <= zero:
            return zero, zero, zero   # no tensile principal stress (most of a body, most steps)
        # the principal direction θ = ½ atan2(2 Sxy, Sxx − Syy) by its double angle, without
        # trigonometry: cos 2θ = dev/rad, sin 2θ = Sxy/rad (θ = 0 where the stress is isotropic)
        inv_rad = one / rad if rad > zero else zero
        cos2 = dev * inv_rad if rad > zero else one
        sin2 = sxy * inv_rad
        cc, ss, cs = half * (one + cos2), half * (one - cos2), half * sin2
        w = -eps / (rho * rho)
        r1 = w * s1
        r2 = w * s2 if s2 > zero else zero
        return cc * r1 + ss * r2, cs * (r1 - r2), ss * r1 + cc * r2

    @njit(inline="always", cache=True)
    def pair_weight(w, inv_w_dx, n):
        """Gray 2001: f^n = (W_ij/W(Δp))^n, Δp the rest spacing [-].

        w = W_ij [1/m²], inv_w_dx = 1/W(Δp) [m²]; n [-].
        """
        f = w * inv_w_dx
        if n == four:   # the usual exponent, without a pow() call in the pair loop
            f2 = f * f
            return f2 * f2
        return f ** n

    @njit(inline="always", cache=True)
    def shifted_pair_weight(w, inv_w_dx, n):
        """Gray 2001: f^n, less (sphcut's variant) its value at the rest spacing: max(f^n − 1, 0)
        [-]. No pair at or beyond Δp feels it, so a smoothly strained lattice keeps its stiffness.

        w = W_ij [1/m²], inv_w_dx = 1/W(Δp) [m²]; n [-].
        """
        return max(pair_weight(w, inv_w_dx, n) - one, zero)

    @njit(inline="always", cache=True)
    def xsph_weight(m_j, W, eps, inv_rho_bar):
        """Eq. (16): XSPH weight ε m_j W_ij / ρ̄_ij, ρ̄ = (ρ_i + ρ_j)/2 [-] (times v_j − v_i).

        m_j [kg/m], W [1/m²], eps [-] (paper's β = 0.3 equals ε = 0.15), inv_rho_bar = 1/ρ̄
        [m³/kg].
        """
        return eps * m_j * W * inv_rho_bar

    return (pair_reciprocals, artificial_viscosity, artificial_stress, pair_weight,
            shifted_pair_weight, xsph_weight)
