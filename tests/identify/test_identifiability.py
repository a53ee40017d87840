"""Identifiability on the quick case: forces simulated at a known (μ0, q) between grid points play
the experiment; the grid around it, simulated in the same batch, and the spline fit must recover
μ0. q is weakly identified in a cut this short (the rake face stays far below Tm, so θ^q barely
matters): the test records the interval of q that the surface cannot tell apart."""
import numpy as np
import pytest

from sphcut_cli.case.load import load_case
from sphcut_cli.identify.steady import steady_forces
from sphcut_cli.identify.surface import fit_surface, relative_errors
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


def test_mu0_is_recovered_within_0_05(forces):
    Fc_exp, Ft_exp, Fc, Ft = forces
    opt, surface = fit_surface(MU0, Q, Fc, Ft, Fc_exp, Ft_exp)
    print(f"recovered μ0 = {opt.mu0:.3f}, q = {opt.q:.3f} (truth {TRUTH}); δF̂ = {opt.err_F:.4f}")
    assert opt.mu0 == pytest.approx(TRUTH[0], abs=0.05)


def test_q_interval_that_the_surface_cannot_resolve(forces):
    Fc_exp, Ft_exp, Fc, Ft = forces
    _, _, err = relative_errors(Fc, Ft, Fc_exp, Ft_exp)
    # at the best μ0 row, how much does δF̂ vary along q? the spread of Ft with q says it
    ft_spread = (Ft.max(axis=1) - Ft.min(axis=1)) / Ft.mean(axis=1)
    print(f"relative Ft spread along q per μ0 row: {np.round(ft_spread, 3)}")
    opt, surface = fit_surface(MU0, Q, Fc, Ft, Fc_exp, Ft_exp)
    qs = np.linspace(Q[0], Q[-1], 200)
    along = np.array([surface(opt.mu0, q) for q in qs])
    flat = qs[along <= opt.err_F + 0.01]          # within 1 % of δF̂ of the optimum
    print(f"q with δF̂ within 1 % of the optimum: [{flat.min():.2f}, {flat.max():.2f}]")
    assert flat.min() <= TRUTH[1] <= flat.max()
