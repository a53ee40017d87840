"""The time-step rule (docs/method.md §6): the fastest wave, the spectral factors re-derived, the
heat step's sharp bound through the engine, and plates of other materials that complete with
the thin-plate period."""
import math

import numpy as np
import pytest

from sphcut_cli.bench.metrics import plate_period_error
from sphcut_cli.case.models import Numerics
from sphcut_cli.engine.cpu import CpuEngine
from sphcut_cli.engine.spectrum import fastest_diffusion, fastest_mode
from sphcut_cli.physics.layout import T
from sphcut_cli.scenes.common import material_row
from sphcut_cli.scenes.time_step import (
    BROOKSHAW, CORRECTED_GRADIENT, H_OVER_DX, KERNEL_GRADIENT, derived_factors,
    mechanical_time_step, p_wave_speed, reference_block, spectral_factor,
)
from tests.validation.helpers import run


def test_the_fastest_wave_is_the_pressure_wave_by_hand():
    # E = 200 GPa, ν = 0.3, ρ = 7850: c_p² = E (1 − ν) / ((1 + ν)(1 − 2ν) ρ)
    row = material_row(7850.0, 200e9, 0.3)
    assert p_wave_speed(row) == pytest.approx(math.sqrt(200e9 * 0.7 / (1.3 * 0.4 * 7850.0)))
    assert p_wave_speed(row) == pytest.approx(5856.4, rel=1e-4)


def test_the_step_is_cfl_over_the_fastest_mode():
    num = Numerics(h_over_dx=1.5, cfl=0.64)
    row = material_row(7850.0, 200e9, 0.3)
    a = KERNEL_GRADIENT[H_OVER_DX.index(1.5)]
    h = 1.5e-5
    assert mechanical_time_step(num, h, [row], 5.0) == pytest.approx(
        0.64 * h / (a * 5856.37 + 5.0), rel=1e-5)


@pytest.mark.parametrize("h_over_dx", [1.3, 1.5])
def test_the_tabulated_factors_are_what_the_power_iteration_derives(h_over_dx):
    k = H_OVER_DX.index(h_over_dx)
    kernel, corrected, heat = derived_factors(h_over_dx)
    assert kernel == pytest.approx(KERNEL_GRADIENT[k], rel=0.01)
    assert corrected == pytest.approx(CORRECTED_GRADIENT[k], rel=0.02)
    assert heat == pytest.approx(BROOKSHAW[k], rel=0.01)


@pytest.mark.parametrize("corrected", [False, True])
def test_the_fastest_mode_scales_with_the_pressure_wave_for_any_material(corrected):
    """ω_max h/c_p is the operator's, not the material's: exactly the same for E and ρ a
    hundredfold apart (c_p carries them), within 8 % for ν from 0 to 0.49 (what makes cfl one
    margin for every material)."""
    def factor(E, nu, rho):
        state, options, dx = reference_block(1.3, corrected, E=E, nu=nu, density=rho, side=16)
        omega, _ = fastest_mode(state, options, iterations=120)
        return omega * 1.3 * dx / float(p_wave_speed(state.mat[0]))
    at_03 = factor(1e9, 0.3, 1000.0)
    assert factor(1e11, 0.3, 10.0) == pytest.approx(at_03, rel=1e-6)
    assert factor(1e7, 0.3, 1e5) == pytest.approx(at_03, rel=1e-6)
    for nu in (0.0, 0.49):
        assert factor(1e9, nu, 1000.0) == pytest.approx(at_03, rel=0.08)
    assert spectral_factor(1.3, corrected) == pytest.approx(at_03, rel=0.03)


def test_the_heat_step_is_stable_to_its_bound_and_not_beyond():
    """The predictor–corrector's amplification on the negative real axis reaches 1 at λ dt = 1
    (by hand: μ² + μ/2 − 1/2 = 0 there, μ = 1/2 and −1): through the engine, the top mode of
    the Brookshaw Laplacian decays at 0.9/λ_max and grows at 1.1/λ_max."""
    state, options, dx = reference_block(1.5, heat=True, side=16)
    lam, _ = fastest_diffusion(state, options, iterations=120)
    rng = np.random.default_rng(1)
    spread = {}
    for ratio in (0.9, 1.1):
        st, _, _ = reference_block(1.5, heat=True, side=16)
        st.s[T] = 300.0 + rng.standard_normal(st.n)
        engine = CpuEngine(options)
        engine.prepare(st)
        for k in range(300):
            engine.step(st, ratio / lam, k * ratio / lam)
        spread[ratio] = float(np.std(st.s[T]))
    assert spread[0.9] < 1.0 and spread[1.1] > 1e3


# E two decades apart, ν from 0 to 0.45 (the period error does not depend on E or ρ at one ν:
# dimensional analysis, tested above to 1e-6)
CI_GRID = [(0.0, 0.002, 1000.0), (0.3, 0.2, 1000.0), (0.45, 0.002, 1000.0)]


@pytest.mark.parametrize("nu, E_GPa, rho", CI_GRID)
def test_plates_of_other_materials_complete_with_the_thin_plate_period(tmp_path, nu, E_GPa, rho):
    """The validation plate with its material changed (ν, E, ρ) at the default margin: it
    completes and its period (twice the tip's first return through zero) is within 3 % of the
    plane-strain thin-plate formula; `sphcut bench --suite full` runs the whole grid."""
    from sphcut_cli.scenes.plate import thin_plate_period
    period = thin_plate_period(0.2, 0.02, E_GPa * 1e9, nu, rho)
    case, res, h, _ = run(tmp_path, "plate", f"plate.material.poisson_ratio={nu}",
                          f"plate.material.youngs_modulus_GPa={E_GPa}",
                          f"plate.material.density_kg_m3={rho}",
                          f"plate.end_time_s={0.65 * period}", "output.snapshots=1")
    assert res.status == "complete", res.failure_reason
    assert plate_period_error(case, h) < 0.03
