"""Johnson–Cook flow stress (Eq. 8) against hand values, and the radial return."""
import math

import numpy as np
import pytest

from sphcut_cli.physics.build import make_scalar_physics

ph = make_scalar_physics("float64")
# the paper's Ti6Al4V: A, B [Pa], C, m, n, ε̇0 [1/s], Tr, Tm [K]
JC = (862e6, 331e6, 0.01, 0.8, 0.35, 1.0, 300.0, 1878.0)
G = 110e9 / (2 * 1.35)


def test_flow_stress_table_2_reference_state():
    # no strain, at rest, at Tr: σ_y = A
    assert ph.flow_stress(JC, 0.0, 0.0, 300.0) == pytest.approx(862e6, rel=1e-14)


def test_flow_stress_hand_value():
    eps, rate, T = 0.1, 1000.0, 500.0
    hand = (862e6 + 331e6 * 0.1 ** 0.35) * (1 + 0.01 * math.log(1 + 1000.0)) * \
        (1 - (200.0 / 1578.0) ** 0.8)
    assert ph.flow_stress(JC, eps, rate, T) == pytest.approx(hand, rel=1e-13)
    assert hand == pytest.approx(872.79e6, rel=1e-4)  # written out by hand


def test_rate_term_approaches_johnson_cook_at_high_rates():
    for rate in (1e3, 1e5):
        assert ph.rate_factor(rate, 1.0, 0.01) == pytest.approx(1 + 0.01 * math.log(rate),
                                                                abs=0.01 / rate * 1.01)


@pytest.mark.parametrize("T, expected", [(100.0, 862e6), (1878.0, 0.0), (3000.0, 0.0)])
def test_temperature_is_clamped(T, expected):
    assert ph.flow_stress(JC, 0.0, 0.0, T) == pytest.approx(expected, abs=1.0)


def test_no_plastic_flow_below_yield():
    s = 100e6
    out = ph.radial_return(JC, G, s, 0.0, -s, 0.0, 0.0, 300.0, 1e-9, 1e-12, 50, 0.0)
    assert out[4] == 0.0 and out[0] == s and not out[6]


STATES = {  # deviatoric trial states (Sxx, Sxy, Syy, Szz) [Pa], well above yield
    "pure_shear": (0.0, 2.0e9, 0.0, 0.0),
    "uniaxial": (2.4e9, 0.0, -1.2e9, -1.2e9),
    "mixed": (1.0e9, 1.2e9, -0.3e9, -0.7e9),
}


@pytest.mark.parametrize("name", STATES)
@pytest.mark.parametrize("T", [300.0, 900.0])
def test_return_lands_on_the_yield_surface(name, T):
    sxx, sxy, syy, szz = STATES[name]
    eps0, dt = 0.2, 1e-9
    nxx, nxy, nyy, nzz, de, sy, failed = ph.radial_return(JC, G, sxx, sxy, syy, szz, eps0, T,
                                                          dt, 1e-12, 50, 0.0)
    assert not failed
    mises = math.sqrt(1.5 * (nxx ** 2 + nyy ** 2 + nzz ** 2 + 2 * nxy ** 2))
    assert mises == pytest.approx(ph.flow_stress(JC, eps0 + de, de / dt, T), rel=1e-9)
    # radial: the direction of the deviator is kept, and ‖S_tr‖ − ‖S‖ = 2G Δλ = 2G √(3/2) Δε̄
    norm = lambda a, b, c, d: math.sqrt(a * a + c * c + d * d + 2 * b * b)
    assert nxy * sxx == pytest.approx(nxx * sxy, rel=1e-12, abs=1e-3)
    assert norm(sxx, sxy, syy, szz) - norm(nxx, nxy, nyy, nzz) == \
        pytest.approx(2 * G * math.sqrt(1.5) * de, rel=1e-9)


def test_pure_shear_yields_at_sigma_y_over_root_3():
    """Shear yield stress τ_y = σ_y/√3 (the reference solver's norm gives √2 times that)."""
    tau = 1.0e9
    _, nxy, _, _, de, sy, _ = ph.radial_return(JC, G, 0.0, tau, 0.0, 0.0, 0.0, 300.0, 1.0,
                                               1e-12, 50, 0.0)
    assert nxy == pytest.approx(sy / math.sqrt(3), rel=1e-9)


def test_return_failure_is_flagged_not_swallowed():
    out = ph.radial_return(JC, G, 0.0, 5e9, 0.0, 0.0, 0.0, 300.0, 1e-9, 1e-15, 1, 0.0)
    assert out[6]


@pytest.mark.parametrize("eps", [0.0, 1.6e-8, 1e-3, 0.5])
@pytest.mark.parametrize("over", [1.0 + 1e-9, 1.0001, 1.5, 3.0])
def test_return_converges_at_first_yield_and_nanosecond_steps(eps, over):
    # a cutting step is ~1 ns; at ε̄ → 0 the slope n B ε̄^(n−1) is near-singular (the default
    # case once failed here, at ε̄ = 1.6e-8 just past yield)
    sy0 = ph.flow_stress(JC, eps, 0.0, 300.0)
    sxy = over * sy0 / math.sqrt(3.0)              # pure shear: von Mises = √3 |S_xy|
    sxx, sxy, syy, szz, de, sy, failed = ph.radial_return(JC, G, 0.0, sxy, 0.0, 0.0, eps, 300.0,
                                                          1e-9, 1e-10, 50, 0.0)
    assert not failed
    assert ph.von_mises(sxx, sxy, syy, szz) == pytest.approx(sy, rel=1e-8)


# AISI 1045 (Jaspers & Dautzenberg 2002): n = 0.234, so just past first yield the root Δλ lies
# tens of decades below the perfectly plastic bracket (B (√⅔Δλ)ⁿ meets an excess of 10⁻⁹ σ_y
# near Δλ ~ 10⁻³⁹), beyond any tolerance on Δλ itself
JC_1045 = (553.1e6, 600.8e6, 0.0134, 1.0, 0.234, 1.0, 300.0, 1733.0)
G_1045 = 205e9 / (2 * 1.29)


@pytest.mark.parametrize("over", [1.0 + 1e-12, 1.0 + 1e-9, 1.0 + 1e-6, 1.0001, 1.5])
@pytest.mark.parametrize("eps", [0.0, 4.5e-11])
def test_a_steep_first_yield_returns_onto_the_yield_surface(eps, over):
    sy0 = ph.flow_stress(JC_1045, eps, 0.0, 300.0)
    sxx, sxy, syy, szz, de, sy, failed = ph.radial_return(
        JC_1045, G_1045, 0.2 * sy0, over * sy0 / math.sqrt(3.0), -0.2 * sy0, 0.0, eps, 300.0,
        2.9e-9, 1e-10, 50, 0.0)
    trial = ph.von_mises(0.2 * sy0, over * sy0 / math.sqrt(3.0), -0.2 * sy0, 0.0)
    assert not failed
    # consistency: on the surface between the yield stress before the step and the trial's
    assert sy0 * (1 - 1e-9) <= ph.von_mises(sxx, sxy, syy, szz) <= trial * (1 + 1e-12)
    assert ph.von_mises(sxx, sxy, syy, szz) == pytest.approx(
        ph.flow_stress(JC_1045, eps + de, de / 2.9e-9, 300.0), rel=1e-3)


# The reproduction switch: the paper's solver checks yield on the true von Mises stress and then
# returns onto √(Sxx² + Syy² + Szz² + Sxy²) (method.md §2). Hand values of σ_vm/σ_y after that
# return: ‖S_tr‖/‖S_tr‖_ref, the radial return keeping the deviator's direction.
ref = make_scalar_physics("float64", "reference_solver")
REFERENCE_RATIO = {"pure_shear": math.sqrt(2.0),                           # √(2τ²)/√(τ²)
                   "uniaxial": 1.0,                                        # no shear
                   "mixed": math.sqrt((1 + 0.09 + 0.49 + 2 * 1.44) / (1 + 0.09 + 0.49 + 1.44))}


@pytest.mark.parametrize("name", STATES)
@pytest.mark.parametrize("norm", ["correct", "reference_solver"])
def test_von_mises_over_yield_after_the_return_with_either_norm(name, norm):
    phn = make_scalar_physics("float64", norm)
    eps0, dt, T = 0.2, 1e-9, 600.0
    nxx, nxy, nyy, nzz, de, sy, failed = phn.radial_return(JC, G, *STATES[name], eps0, T, dt,
                                                           1e-12, 50, 0.0)
    assert not failed and de > 0
    assert sy == pytest.approx(ph.flow_stress(JC, eps0 + de, de / dt, T), rel=1e-12)
    expected = REFERENCE_RATIO[name] if norm == "reference_solver" else 1.0
    assert ph.von_mises(nxx, nxy, nyy, nzz) / sy == pytest.approx(expected, rel=1e-9)


def test_reference_norm_leaves_a_shear_between_its_surface_and_von_mises_elastic():
    # τ between σ_y/√3 (von Mises yields) and √⅔ σ_y (the reference norm's surface): the check
    # says plastic, the return finds nothing to return, as the reference solver's Δλ → 0
    tau = 0.7 * 862e6
    out = ref.radial_return(JC, G, 0.0, tau, 0.0, 0.0, 0.0, 300.0, 1e-9, 1e-12, 50, 0.0)
    assert out[:4] == (0.0, tau, 0.0, 0.0) and out[4] == 0.0 and not out[6]


def test_reference_norm_is_refused_by_name():
    from sphcut_cli.physics.plasticity import make_plasticity
    with pytest.raises(ValueError, match="return_norm"):
        make_plasticity(float, ph.deviator_norm, "reference")


@pytest.mark.parametrize("start", [0.0, 0.3, 1.0, 3.0], ids=lambda f: f"start-{f}")
@pytest.mark.parametrize("norm", ["correct", "reference_solver"])
def test_return_matches_the_naive_bisection_on_random_states(norm, start):
    """From the bracket's top (start 0) or from a multiple of the answer's Δλ (a warm start
    near it, or beyond the bracket, where it falls back to the top)."""
    from tests import naive
    phn = make_scalar_physics("float64", norm)
    rng = np.random.default_rng(3)
    returned = 0
    for _ in range(200):
        sxx, sxy, syy = rng.normal(0.0, 1.2e9, 3)
        S = (sxx, sxy, syy, -sxx - syy)
        eps, T, dt = rng.uniform(0, 1), rng.uniform(300, 1500), 10 ** rng.uniform(-10, -8)
        S_ref, de_ref = naive.radial_return(JC, G, S, eps, T, dt, norm)
        dl_start = start * math.sqrt(1.5) * de_ref
        out = phn.radial_return(JC, G, *S, eps, T, dt, 1e-13, 100, dl_start)
        assert not out[6]
        assert np.allclose(out[:4], S_ref, rtol=1e-9, atol=1e-6 * np.abs(S).max())
        assert out[4] == pytest.approx(de_ref, rel=1e-8, abs=1e-15)
        returned += de_ref > 0
    assert returned > 100
