"""Heat conduction (Brookshaw Laplacian) and heat sources."""
from numba import njit


def make_heat(F):
    zero, two = F(0.0), F(2.0)

    @njit(inline="always", cache=True)
    def pair_conductivity(k_i, k_j):
        """method.md §1: pair conductivity, harmonic mean k_ij = 2 k_i k_j/(k_i + k_j) [W/(m K)].

        k_i, k_j [W/(m K)]. Symmetric, so the pair flux is antisymmetric across two materials.
        """
        if k_i == k_j:   # one material: the mean is k itself, without a division
            return k_i
        s = k_i + k_j
        if s <= zero:
            return zero
        return two * k_i * k_j / s

    @njit(inline="always", cache=True)
    def pair_heat_flux(k_ij, T_i, T_j, rdotgrad, V_j, inv_den):
        """Eq. (15): Brookshaw term of ρ_i c_i dT_i/dt, 2 k_ij (T_i − T_j)(r_ij·∇W)/(r² + 0.01h²) V_j [W/m³].

        k_ij [W/(m K)], T [K], rdotgrad = r_ij·∇_iW_ij [1/m²], V_j [m²],
        inv_den = 1/(r² + 0.01h²) [1/m²].
        """
        return two * k_ij * (T_i - T_j) * rdotgrad * inv_den * V_j

    @njit(inline="always", cache=True)
    def mirror_temperature(T_own, T_mirror, odd):
        """Carslaw & Jaeger 1959: images, T_mirror beyond an adiabatic wall (even, zero flux) and
        2 T_s − T_mirror beyond a face held at T_s = T_own (odd, T = T_s on the face) [K]."""
        return two * T_own - T_mirror if odd else T_mirror

    @njit(inline="always", cache=True)
    def plastic_heating(chi, flow_stress, d_eps, rho, cp):
        """Eq. (7): plastic heat ΔT = χ σ_y Δε̄ / (ρ c_p) [K].

        chi [-], flow_stress [Pa], d_eps [-], rho [kg/m³], cp [J/(kg K)].
        """
        return chi * flow_stress * d_eps / (rho * cp)

    return pair_conductivity, pair_heat_flux, mirror_temperature, plastic_heating
