"""Gray's artificial stress against the eigen-decomposition of the stress (numpy.linalg.eigh):
R = Σ_k r_k n_k n_kᵀ, r_k = −ε σ_k/ρ² where σ_k > 0."""
import numpy as np
import pytest

from sphcut_cli.physics.build import make_scalar_physics
from tests import naive

ph = make_scalar_physics("float64")
RHO, EPS = 4430.0, 0.3


def gray(sxx, sxy, syy):
    return np.array(ph.artificial_stress(sxx, sxy, syy, RHO, EPS))


@pytest.mark.parametrize("seed", [1, 2])
def test_the_artificial_stress_rotates_back_the_tensile_principal_stresses(seed):
    rng = np.random.default_rng(seed)
    S = rng.normal(0.0, 5e8, (300, 3))
    ref = naive.artificial_stress(S[:, 0], S[:, 1], S[:, 2], np.full(300, RHO), EPS)
    for (sxx, sxy, syy), R in zip(S, ref):
        np.testing.assert_allclose(gray(sxx, sxy, syy), [R[0, 0], R[0, 1], R[1, 1]],
                                   rtol=1e-12, atol=1e-12 * np.abs(R).max() + 1e-300)


def test_by_hand_isotropic_tension_pure_shear_and_compression():
    w = -EPS / RHO ** 2
    # isotropic tension σ: both principal stresses σ, R = w σ I (the direction is any)
    np.testing.assert_allclose(gray(2e8, 0.0, 2e8), [w * 2e8, 0.0, w * 2e8], rtol=1e-15)
    # pure shear τ: principal ±τ at 45°, R = (w τ/2) [[1, 1], [1, 1]]
    np.testing.assert_allclose(gray(0.0, 3e8, 0.0), [w * 1.5e8, w * 1.5e8, w * 1.5e8],
                               rtol=1e-15)
    # uniaxial tension along y
    np.testing.assert_allclose(gray(0.0, 0.0, 1e8), [0.0, 0.0, w * 1e8], rtol=1e-15, atol=0)
    assert tuple(gray(-1e8, 5e7, -2e8)) == (0.0, 0.0, 0.0)   # compression: none
