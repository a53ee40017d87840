"""2D cubic B-spline (M4) smoothing kernel, support 2h."""
import math

from numba import njit


def make_kernel(F):
    """Kernel value and radial derivative for float type F (constants typed, no promotion)."""
    sigma = F(10.0 / (7.0 * math.pi))
    zero, one, two = F(0.0), F(1.0), F(2.0)
    c15, c075, c025, c3, c225 = F(1.5), F(0.75), F(0.25), F(3.0), F(2.25)

    @njit(inline="always", cache=True)
    def kernel_value(r, h):
        """Eq. (9): cubic B-spline W(r, h) = σ/h² w(q), σ = 10/(7π) [1/m²].

        r, h [m]. Outer branch 0.25 (2 - q)³ (the reference solver's (2 - q)⁶ is a bug).
        """
        q = r / h
        s = sigma / (h * h)
        if q < one:
            return s * (one - c15 * q * q + c075 * q * q * q)
        if q < two:
            t = two - q
            return s * c025 * t * t * t
        return zero

    @njit(inline="always", cache=True)
    def kernel_derivative(r, h):
        """Eq. (9): radial derivative dW/dr of the cubic B-spline [1/m³].

        r, h [m]; zero outside the support 2h.
        """
        q = r / h
        s = sigma / (h * h * h)
        if q < one:
            return s * (-c3 * q + c225 * q * q)
        if q < two:
            t = two - q
            return -c075 * s * t * t
        return zero

    @njit(inline="always", cache=True)
    def kernel_pair(r, inv_r, inv_h):
        """Eq. (9): W(r, h) [1/m²] and (1/r) dW/dr [1/m⁴] of the cubic B-spline together, for
        the pair loop, from r and the reciprocals 1/r, 1/h the loop already holds (a division is
        the pair loop's dearest operation; none is left here).

        r > 0 [m], inv_r [1/m] (read only beyond q = 1), inv_h [1/m]; both zero outside 2h.
        """
        q = r * inv_h
        s = sigma * inv_h * inv_h
        if q < one:
            return (s * (one - c15 * q * q + c075 * q * q * q),
                    s * inv_h * inv_h * (-c3 + c225 * q))
        if q < two:
            t = two - q
            return s * c025 * t * t * t, -c075 * s * inv_h * t * t * inv_r
        return zero, zero

    return kernel_value, kernel_derivative, kernel_pair
