"""Artificial viscosity (Monaghan), artificial stress (Gray, Monaghan & Swift 2001) and its pair
weights, XSPH."""
import math

from numba import njit


def make_stabilisers(F):
    zero, half, one, two, four, c001 = F(0.0), F(0.5), F(1.0), F(2.0), F(4.0), F(0.01)

    @njit(inline="always", cache=True)
    def artificial_viscosity(vr, r2, h, c_i, c_j, rho_i, rho_j, alpha, beta):
        """Monaghan 1992: Π_ij = (−α c̄ μ_ij + β μ_ij²)/ρ̄, μ_ij = h v_ij·r_ij/(r² + 0.01h²) [m⁵/(kg s²)].

        vr = v_ij·r_ij [m²/s], r2 [m²], h [m], c [m/s], rho [kg/m³]; zero for separating pairs.
        """
        if vr >= zero:
            return zero
        mu = h * vr / (r2 + c001 * h * h)
        return (-alpha * half * (c_i + c_j) * mu + beta * mu * mu) / (half * (rho_i + rho_j))

    @njit(inline="always", cache=True)
    def artificial_stress(sxx, sxy, syy, rho, eps):
        """Gray 2001: R = −ε σ'/ρ² on tensile principal stresses, rotated back [Pa m⁶/kg²].

        sxx, sxy, syy total in-plane Cauchy stress [Pa]; rho [kg/m³]; eps [-]. Returns (Rxx, Rxy, Ryy).
        """
        theta = half * math.atan2(two * sxy, sxx - syy)
        c = math.cos(theta)
        s = math.sin(theta)
        s1 = c * c * sxx + two * c * s * sxy + s * s * syy
        s2 = s * s * sxx - two * c * s * sxy + c * c * syy
        w = -eps / (rho * rho)
        r1 = w * s1 if s1 > zero else zero
        r2 = w * s2 if s2 > zero else zero
        return c * c * r1 + s * s * r2, c * s * (r1 - r2), s * s * r1 + c * c * r2

    @njit(inline="always", cache=True)
    def pair_weight(w, w_dx, n):
        """Gray 2001: f^n = (W_ij/W(Δp))^n, Δp the rest spacing [-].

        w = W_ij, w_dx = W(Δp) [1/m²]; n [-].
        """
        f = w / w_dx
        if n == four:   # the usual exponent, without a pow() call in the pair loop
            f2 = f * f
            return f2 * f2
        return f ** n

    @njit(inline="always", cache=True)
    def shifted_pair_weight(w, w_dx, n):
        """Gray 2001: f^n, less (sphcut's variant) its value at the rest spacing: max(f^n − 1, 0)
        [-]. No pair at or beyond Δp feels it, so a smoothly strained lattice keeps its stiffness.

        w = W_ij, w_dx = W(Δp) [1/m²]; n [-].
        """
        return max(pair_weight(w, w_dx, n) - one, zero)

    @njit(inline="always", cache=True)
    def xsph_weight(m_j, rho_i, rho_j, W, eps):
        """Eq. (16): XSPH weight ε m_j W_ij / ρ̄_ij, ρ̄ = (ρ_i + ρ_j)/2 [-] (times v_j − v_i).

        m_j [kg/m], rho [kg/m³], W [1/m²], eps [-] (paper's β = 0.3 equals ε = 0.15).
        """
        return eps * m_j * W / (half * (rho_i + rho_j))

    return (artificial_viscosity, artificial_stress, pair_weight, shifted_pair_weight,
            xsph_weight)
