"""Oscillating plate (Gray, Monaghan & Swift 2001): period against the thin-plate theory and
against a NumPy modal analysis of the discrete plate, and the tensile instability without
artificial stress detected by the health checks."""
import pytest

from sphcut_cli.bench.metrics import zero_crossings
from sphcut_cli.case.load import load_case
from sphcut_cli.scenes.plate import thin_plate_period
from tests.conftest import CASES
from tests.validation.helpers import run
from tests.validation.plate_fem import fem_period
from tests.validation.plate_modes import modal_period

T_THEORY = 0.254  # s, docs/validation.md (plane strain, thin plate)


def test_theory_period_from_the_formula():
    assert thin_plate_period(0.2, 0.02, 2.0e6, 0.3975, 1000.0) == pytest.approx(T_THEORY, rel=2e-3)


def test_finite_element_reference_meets_the_thin_plate_formula_when_slender():
    # at L/H = 50 shear, rotary inertia and the clamp's Poisson restraint are below 0.1 %
    assert fem_period(1.0, 0.02, 2.0e6, 0.3975, 1000.0, across=4, along_per_across=50) == \
        pytest.approx(thin_plate_period(1.0, 0.02, 2.0e6, 0.3975, 1000.0), rel=1.5e-3)


def continuum_period(across=8):
    """The benchmark plate's plane-strain period by finite elements: 0.2551 s on 8 elements
    across, 0.4 % above the thin-plate formula (16 across: 0.25518 s, converged to 0.03 %)."""
    case = load_case(CASES / "validation" / "plate.toml", [])
    p = case.plate
    return fem_period(p.length_m, p.thickness_m, p.material.youngs_modulus_GPa * 1e9,
                      p.material.poisson_ratio, p.material.density_kg_m3, across=across)


def _period(tmp_path, *overrides):
    case, res, h, _ = run(tmp_path, "plate", *overrides)
    assert res.status == "complete", res.failure_reason
    tc = zero_crossings(h["time"], h["tip_y"])
    return 2 * (tc[1] - tc[0]) if len(tc) > 1 else 2 * tc[0]


@pytest.fixture(scope="module")
def period(tmp_path_factory):
    """period(*overrides) [s], each set of overrides run once per module."""
    done = {}

    def get(*overrides):
        if overrides not in done:
            done[overrides] = _period(tmp_path_factory.mktemp("plate"), *overrides)
        return done[overrides]
    return get


CLASSIC = "numerics.gradient_correction=false"
HELD = "plate.clamp_face_images=false"


def plate_modal_period(per_thickness):
    case = load_case(CASES / "validation" / "plate.toml", [])
    p = case.plate
    return modal_period(p.length_m, p.thickness_m, p.clamp_length_fraction * p.length_m,
                        per_thickness, case.numerics.h_over_dx,
                        p.material.youngs_modulus_GPa * 1e9, p.material.poisson_ratio,
                        p.material.density_kg_m3, face_images=p.clamp_face_images)


def test_shifted_artificial_stress_keeps_the_discrete_plates_period(period):
    # at V_f = 0.01 with the case's artificial stress (ε = 3 on max(f^n − 1, 0)) the engine has
    # the period of its own linear operator: the stabiliser costs nothing on the period (Gray's
    # f^n at ε = 0.3 cost +5 %: 0.275 s)
    assert period("plate.end_time_s=0.17") == pytest.approx(plate_modal_period(10), rel=0.005)


def test_small_vibrations_without_artificial_stress_keep_the_discrete_plates_period(period):
    # the scheme's own linear period, the one it would have without a tensile instability: at
    # V_f = 0.001 the instability has no time to grow (at V_f = 0.003 on a clamp held at rest,
    # it had: +18 %)
    modal = plate_modal_period(10)
    assert period("plate.end_time_s=0.17", "plate.tip_speed_fraction=0.001",
                  "numerics.artificial_stress.epsilon=0.0") == pytest.approx(modal, rel=0.005)
    # the discretisation's share falls with resolution, towards the continuum's period (the
    # finite elements', 0.2552 s): +0.87 % at H/dx = 10, +0.32 % at 20 (plate_modes.py)
    fine, continuum = plate_modal_period(20), continuum_period()
    assert T_THEORY < continuum < fine < modal
    assert fine - continuum < 0.55 * (modal - continuum)


def test_period_within_2_percent_at_H_over_dx_10(period):
    # 0.2574 s (+1.4 %): the clamp face held by images, the shifted artificial stress; with the
    # clamp's first row held at rest 0.262 s (+3.1 %), with Gray's weight at ε = 0.3 0.275 s
    assert period("plate.end_time_s=0.17") == pytest.approx(T_THEORY, rel=0.02)


def test_gradient_correction_halves_the_period_error(period):
    corrected = period("plate.end_time_s=0.17")
    classic = period("plate.end_time_s=0.17", CLASSIC)
    assert T_THEORY < corrected
    assert abs(corrected / T_THEORY - 1) < 0.6 * abs(classic / T_THEORY - 1)


SYMPLECTIC = 'numerics.integrator="symplectic_euler"'


def test_the_symplectic_euler_scheme_keeps_the_discrete_plates_period(period):
    # at its default step, three times the predictor–corrector's (cfl 1.5 against 0.5): the
    # scheme's own period error, (ω dt)²/24 on a mode, is 10⁻⁷ on the plate's bending mode
    assert period("plate.end_time_s=0.17", SYMPLECTIC) == \
        pytest.approx(plate_modal_period(10), rel=0.005)


def test_the_symplectic_euler_scheme_fails_beyond_its_bound(tmp_path):
    # an undamped mode of the scheme grows once ω dt > 2 (its amplification matrix
    # [[1, −θ], [θ, 1 − θ²]] has trace 2 − θ² and determinant 1); the energy check stops it
    _, res, _, _ = run(tmp_path, "plate", SYMPLECTIC, "numerics.cfl=2.05",
                       "plate.end_time_s=0.03")
    assert res.status == "failed"
    assert res.failure_reason.startswith("energy_growth"), res.failure_reason


@pytest.mark.slow
def test_period_error_falls_with_resolution(period):
    coarse = period("plate.end_time_s=0.17", CLASSIC)
    fine = period("plate.end_time_s=0.16", "plate.particles_over_thickness=20", CLASSIC)
    assert abs(fine / T_THEORY - 1) < 0.6 * abs(coarse / T_THEORY - 1)
    assert coarse > T_THEORY and fine > T_THEORY  # the SPH plate is softer, never stiffer


def test_tensile_instability_without_artificial_stress_is_detected(tmp_path):
    # on the clamp held at rest (on images the classic plate breaks off at the face instead:
    # test_health_checks.py): its particles part, the stress no longer carries the strain, and
    # the separation check stops it before they pair
    _, res, _, _ = run(tmp_path, "plate", "plate.tip_speed_fraction=0.05", CLASSIC, HELD,
                       "numerics.artificial_stress.epsilon=0.0", "plate.end_time_s=0.2")
    assert res.status == "failed"
    assert res.failure_reason.startswith("separation"), res.failure_reason
    # the large deflection needs Gray's own weight (the shifted one, and the corrected gradient
    # with either, give out by t = 0.09 s)
    _, res, _, _ = run(tmp_path, "plate", "plate.tip_speed_fraction=0.05", CLASSIC, HELD,
                       "numerics.artificial_stress.weight=gray",
                       "numerics.artificial_stress.epsilon=0.3", "plate.end_time_s=0.2")
    assert res.status == "complete", res.failure_reason
