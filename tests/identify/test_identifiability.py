"""Identifiability on the quick cut at its own resolution (17 rows): forces simulated at a known
(μ0, q) between grid points play the experiment; the grid around it is simulated in the same
batch and fitted. Run with -s to see the numbers.

What the two forces identify, measured over five truths at 17 and 21 rows on this grid, and with a
second and third cutting speed, is in docs/validation.md ("What the two forces identify"): the
thrust force carries the information, the two forces pin a curve of (μ0, q) rather than a point,
μ0 is recovered with q free (the weighted fit on cubic response surfaces, within 0.056 in all ten
cases) while q's region spans most of its axis. This test pins the adiabatic tool and the 2.8 µm
edge on which those figures were measured (45 % cheaper than the thermal tool over 0.2 mm)."""
import numpy as np
import pytest

from sphcut_cli.case.load import load_case
from sphcut_cli.identify.steady import steady_forces
from scipy.optimize import minimize_scalar

from sphcut_cli.identify.surface import fit_surface, relative_errors, spline
from sphcut_cli.results.h5 import read_result
from sphcut_cli.simulate import run_case
from tests.conftest import CASES

TRUTH = (0.62, 2.7)   # chosen before any of the fits in docs/validation.md
MU0 = [0.3, 0.5, 0.7, 0.9]
Q = [1.0, 2.5, 4.0, 5.5]
TINY = ["workpiece.particles_over_height=17", "workpiece.length_mm=0.8", "cut.length_mm=0.2",
        "output.snapshots=0", "output.history_rows=60", "tool.thermal=false",
        "tool.edge_radius_mm=0.0028"]   # the edge the findings above were measured with


@pytest.fixture(scope="module")
def forces(tmp_path_factory):
    case = load_case(CASES / "ti6al4v-quick.toml", TINY)
    points = [TRUTH] + [(m, q) for m in MU0 for q in Q]
    results = run_case(case, tmp_path_factory.mktemp("ident"), plots=False, points=points,
                       names=[f"p{k:02d}" for k in range(len(points))])
    assert all(r.status == "complete" for r in results), [r.failure_reason for r in results]
    f = [steady_forces(read_result(r.path)[1]) for r in results]
    Fc = np.array([x["Fc"] for x in f[1:]]).reshape(len(MU0), len(Q))
    Ft = np.array([x["Ft"] for x in f[1:]]).reshape(len(MU0), len(Q))
    return f[0]["Fc"], f[0]["Ft"], Fc, Ft


@pytest.fixture(scope="module")
def fitted(forces):
    Fc_exp, Ft_exp, Fc, Ft = forces
    plain, _ = fit_surface(MU0, Q, Fc, Ft, Fc_exp, Ft_exp)
    # the "measurement" is itself a simulation: its uncertainty is the simulations' scatter
    synthetic, _ = fit_surface(MU0, Q, Fc, Ft, Fc_exp, Ft_exp,
                               uncertainty=(plain.sigma_Fc, plain.sigma_Ft))
    print(f"\ntruth {TRUTH}; paper's surface: μ0 = {plain.mu0:.3f}, q = {plain.q:.2f}; weighted: "
          f"μ0 = {synthetic.weighted_mu0:.3f}, q = {synthetic.weighted_q:.2f}, 68 % region μ0 "
          f"{synthetic.weighted_mu0_interval}, q {synthetic.weighted_q_interval}; σFc = "
          f"{plain.sigma_Fc:.2f}, σFt = {plain.sigma_Ft:.2f} N/mm")
    return plain, synthetic


def test_thrust_force_rises_with_friction_at_every_q(forces):
    # the information the identification lives on: more friction, more thrust
    _, _, _, Ft = forces
    assert (np.diff(Ft, axis=0) > 0).all(), Ft


def test_both_optima_reproduce_the_truth_forces_within_one_runs_scatter(fitted):
    plain, synthetic = fitted
    assert plain.err_F <= plain.noise_err_F     # δF̂ of the surface at its minimum
    assert synthetic.chi2_min <= 2.30


def test_given_q_mu0_is_recovered_within_0_05(forces):
    # the information the two forces hold: along the truth's q, δF̂ of the force splines has its
    # minimum at the truth's μ0
    Fc_exp, Ft_exp, Fc, Ft = forces
    fc, ft = spline(MU0, Q, Fc), spline(MU0, Q, Ft)
    err = minimize_scalar(lambda m: relative_errors(fc(m, TRUTH[1])[0, 0], ft(m, TRUTH[1])[0, 0],
                                                    Fc_exp, Ft_exp)[2],
                          bounds=(MU0[0], MU0[-1]), method="bounded")
    assert err.x == pytest.approx(TRUTH[0], abs=0.05)


def test_mu0_is_recovered_within_0_05_with_q_free(fitted):
    # the weighted fit, on the forces' cubic response surfaces; the paper's surface (a spline of
    # δF̂ through every run's scatter) lands elsewhere on the curve the two forces pin (0.74)
    _, synthetic = fitted
    assert synthetic.weighted_mu0 == pytest.approx(TRUTH[0], abs=0.05)


def test_the_reported_regions_hold_the_truth(fitted):
    # what the fit can promise: the truth lies in the region of the paper's surface within the
    # forces' scatter of its minimum, and in the weighted fit's 68 % region; q is weakly
    # identified (the region spans most of its axis)
    plain, synthetic = fitted
    assert plain.mu0_interval[0] <= TRUTH[0] <= plain.mu0_interval[1]
    assert plain.q_interval[0] <= TRUTH[1] <= plain.q_interval[1]
    assert synthetic.weighted_mu0_interval[0] <= TRUTH[0] <= synthetic.weighted_mu0_interval[1]
    assert synthetic.weighted_q_interval[0] <= TRUTH[1] <= synthetic.weighted_q_interval[1]
    assert np.ptp(synthetic.weighted_q_interval) > 0.5 * (Q[-1] - Q[0])
