"""Identifiability on the quick cut at its own resolution (17 rows): forces simulated at a known
(μ0, q) between grid points play the experiment; the grid around it is simulated in the same
batch and fitted. Run with -s to see the numbers.

What was found (session 4, development machine; five truths, 17 and 21 rows, this grid):
- The thrust force carries the information: it rises with μ0 at every q, and with q only up to
  q ≈ 2.5. The cutting force scatters between neighbouring grid points (σ ≈ 3.4 N/mm about a
  smooth trend at 17 rows) by about as much as it changes over the whole grid.
- So the two forces pin a curve, not a point: μ0 nearly constant for q ≥ 2.5 and rising as q
  falls below it. Given q, μ0 is recovered within 0.05 in 9 of 10 cases (worst +0.084); with q
  free, the minimum slides along the curve.
- |μ0 − truth| with q free, for truths (0.62, 2.7), (0.8, 4.6), (0.4, 1.8), (0.55, 5.0),
  (0.85, 1.5): the paper's surface 0.12, 0.09, 0.10, 0.22, 0.05 at 17 rows and 0.11, 0.01,
  0.01, 0.06, 0.02 at 21 rows; the weighted fit on force splines 0.02, 0.06, 0.03, 0.02, 0.03 at
  17 rows and 0.17, 0.03, 0.01, 0.20, 0.05 at 21 rows. Neither is reliably within 0.05.
- The reported regions held the truth's μ0 in all ten cases: the weighted 68 % region is about
  ±0.15 wide in μ0, and q spans most of its axis.
- 13 rows is too coarse: Ft scatters by 1.6–4 N/mm there, and a cut three times longer did not
  help (μ0 off by 0.2 or more).

Session 5 (same five truths, grid and 17 rows), looking for what would pin the point:
- A second cutting condition does not: joint fits of 318.5 with 159.25 m/min, and of 159.25,
  318.5 and 637 m/min (Σχ², RMS of δF̂), leave |μ0 − truth| at 0.00–0.20 (χ²) and 0.02–0.24
  (δF̂). The contact temperature changes too little with speed for θ^q to separate the q values,
  and each speed adds its own scatter (σFc 3.4, 3.8, 6.1 N/mm at 318.5, 637, 159.25 m/min).
- The thermal tool (the cases' default since session 5) gives the same picture over 0.2 mm of
  cut: paper's surface 0.13, 0.06, 0.10, 0.05, 0.01; weighted 0.01, 0.08, 0.06, 0.03, 0.03. This
  test pins the adiabatic tool, on which the numbers above were measured, and which is 45 %
  cheaper in a cut this short.

Session 6: the weighted fit now matches least-squares cubic response surfaces of the forces
(identify/response.py, 10 terms from the 16 points) instead of interpolating splines, which pass
through each run's scatter. Same five truths, q free: |μ0 − truth| 0.001, 0.028, 0.014, 0.015,
0.027 at 17 rows and 0.036, 0.056, 0.016, 0.008, 0.050 at 21 rows; the 68 % region held the
truth in all ten, and q's region spans most of its axis in all ten (q is not identified)."""
import numpy as np
import pytest

from sphcut_cli.case.load import load_case
from sphcut_cli.identify.steady import steady_forces
from scipy.optimize import minimize_scalar

from sphcut_cli.identify.surface import fit_surface, relative_errors, spline
from sphcut_cli.results.h5 import read_result
from sphcut_cli.simulate import run_case
from tests.conftest import CASES

TRUTH = (0.62, 2.7)   # chosen in session 2, before any of the fits above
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
