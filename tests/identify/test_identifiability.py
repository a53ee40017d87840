"""Identifiability on a coarse quick cut: forces simulated at a known (μ0, q) between grid points play
the experiment; the grid around it is simulated in the same batch and fitted. What was found
(printed with -s): the thrust force follows μ0 and q, the cutting force scatters between
neighbouring points by more than its trend, so at this resolution δF̂ has a valley and μ0 is not
recovered to 0.05 (the strict xfail below carries the numbers).

Finer, the same experiment (run once, session 3, not in CI): 17 rows gave μ0 = 0.74, q = 2.50;
21 rows gave μ0 = 0.51, q = 4.39 (Fc scatter 1.9 % and 2.2 % between neighbours). At 21 rows Ft
alone, interpolated along q = 2.5, gives μ0 = 0.62: Ft rises with both μ0 and q, so its
contours run diagonally through the grid, and Fc, nearly flat, adds scatter rather than a second
direction. Refining does not cure it; the pair (Fc, Ft) pins one combination of μ0 and q."""
import numpy as np
import pytest

from sphcut_cli.case.load import load_case
from sphcut_cli.identify.steady import steady_forces
from sphcut_cli.identify.surface import fit_surface
from sphcut_cli.results.h5 import read_result
from sphcut_cli.simulate import run_case
from tests.conftest import CASES

TRUTH = (0.62, 2.7)
MU0 = [0.3, 0.5, 0.7, 0.9]
Q = [1.0, 2.5, 4.0, 5.5]
TINY = ["workpiece.particles_over_height=13", "workpiece.length_mm=0.8", "cut.length_mm=0.2",
        "output.snapshots=0", "output.history_rows=60"]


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


def test_thrust_force_rises_with_friction_at_every_q(forces):
    # the information the identification lives on: more friction, more thrust
    _, _, _, Ft = forces
    assert (np.diff(Ft, axis=0) > 0).all(), Ft


def test_fitted_point_reproduces_the_truth_forces_within_the_grid_scatter(forces):
    Fc_exp, Ft_exp, Fc, Ft = forces
    opt, _ = fit_surface(MU0, Q, Fc, Ft, Fc_exp, Ft_exp)
    print(f"recovered μ0 = {opt.mu0:.3f}, q = {opt.q:.3f} (truth {TRUTH}), "
          f"surface δFc = {opt.err_Fc:.3f}, δFt = {opt.err_Ft:.3f}")
    # scatter of Fc between neighbouring grid points along q (where Fc should barely change)
    scatter = np.abs(np.diff(Fc, axis=1)).mean() / Fc.mean()
    assert opt.err_Fc <= 2 * scatter and opt.err_Ft <= 2 * scatter


@pytest.mark.xfail(strict=True, reason="#5: at 13 rows μ0 comes out 0.50 for a truth of 0.62: the "
                   "cutting force scatters by ~5 % between neighbouring grid points, more than its "
                   "trend with μ0, and δF̂ weighs Fc like Ft; the thrust force alone follows μ0")
def test_mu0_is_recovered_within_0_05(forces):
    Fc_exp, Ft_exp, Fc, Ft = forces
    opt, _ = fit_surface(MU0, Q, Fc, Ft, Fc_exp, Ft_exp)
    assert opt.mu0 == pytest.approx(TRUTH[0], abs=0.05)


def test_the_reported_intervals_hold_the_truth(forces):
    # what the fit can promise at this resolution: the truth lies in the region of the surface
    # within the forces' own scatter of the minimum, and the fit says how wide that region is
    Fc_exp, Ft_exp, Fc, Ft = forces
    opt, _ = fit_surface(MU0, Q, Fc, Ft, Fc_exp, Ft_exp)
    print(f"μ0 in {opt.mu0_interval}, q in {opt.q_interval}, noise δF̂ {opt.noise_err_F:.3f}")
    assert opt.mu0_interval[0] <= TRUTH[0] <= opt.mu0_interval[1]
    assert opt.q_interval[0] <= TRUTH[1] <= opt.q_interval[1]
