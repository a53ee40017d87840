"""workpiece.moving_ahead_mm: the workpiece further ahead of the tool's tip rests, as its fixed
end does, until the tip comes within reach. Counted on the lattice by hand, and the rates of
the particles that move checked against the gather, which sums every pair from both sides (and,
on a disordered batch, against the NumPy oracle: tests/engine/test_cpu_vs_naive.py)."""
import copy
import math

import numpy as np
import pytest

from sphcut_cli.case.load import load_case
from sphcut_cli.engine.cpu import CpuEngine
from sphcut_cli.physics.layout import FLAGS, MAT, PID, RESTING
from sphcut_cli.scenes import build_scene
from tests.conftest import CASES

QUICK = CASES / "ti6al4v-quick.toml"
AHEAD_MM = 0.6
ROWS = 13


def resting_scene():
    case = load_case(QUICK, [f"workpiece.particles_over_height={ROWS}",
                             f"workpiece.moving_ahead_mm={AHEAD_MM}"])
    return case, build_scene(case)


def lattice_columns_ahead(case, dx, tip_x):
    """Columns of the workpiece lattice (x = k dx, k = 0 … length/dx) at or beyond AHEAD_MM
    ahead of the tip at tip_x [m]."""
    last = round(case.workpiece.length_mm * 1e-3 / dx)
    first = math.ceil((tip_x + AHEAD_MM * 1e-3) / dx - 1e-9)
    return last + 1 - first


def test_the_workpiece_rests_ahead_of_the_tool_until_the_tip_comes_within_reach():
    case, scene = resting_scene()
    state = scene.state()
    tool = scene.tool[0]
    resting = (state.iv[FLAGS] & RESTING) != 0
    assert not resting[state.iv[MAT] == 1].any()      # the tool's particles are not the workpiece
    assert resting.sum() == ROWS * lattice_columns_ahead(case, scene.dx, tool["tip_x0"])
    start = {int(p): state.s[:, k].copy() for k, p in enumerate(state.iv[PID])}
    engine = CpuEngine(scene.options)
    engine.prepare(state)
    n = 3000   # the tip moves 2.3 spacings: two columns start to move, the rest still rest
    for k in range(n):
        engine.step(state, scene.dt, k * scene.dt)
    tip = tool["tip_x0"] + tool["speed"] * n * scene.dt
    resting = (state.iv[FLAGS] & RESTING) != 0
    assert resting.sum() == ROWS * lattice_columns_ahead(case, scene.dx, tip)
    assert resting.sum() < ROWS * lattice_columns_ahead(case, scene.dx, tool["tip_x0"]) - ROWS
    for k in np.nonzero(resting)[0]:   # untouched, bit for bit
        np.testing.assert_array_equal(state.s[:, k], start[int(state.iv[PID, k])])
    moved = [np.any(state.s[:2, k] != start[int(p)][:2]) for k, p in enumerate(state.iv[PID])]
    assert np.count_nonzero(moved) > 0.3 * state.n


@pytest.mark.parametrize("blocks", [False, True])
def test_the_moving_particles_rates_are_the_gathers_and_the_resting_have_none(blocks):
    """The pair sums leave out pairs of two resting particles; every particle that moves gets
    the rates the gather gives it from its whole list (each pair from both sides)."""
    case, scene = resting_scene()
    state = scene.state()
    engine = CpuEngine(scene.options, blocks=blocks)
    engine.prepare(state)
    for k in range(400):   # a stressed, moving state: the tool has touched the workpiece
        engine.step(state, scene.dt, k * scene.dt)
    gathered = copy.deepcopy(state)
    engine.rates_at(state)
    summed_d = state.d.copy()
    reference = CpuEngine(scene.options, gather=True)
    reference.prepare(gathered)
    reference.rates_at(gathered)
    order_s, order_g = np.argsort(state.iv[PID]), np.argsort(gathered.iv[PID])
    d_s, d_g = summed_d[:, order_s], gathered.d[:, order_g]
    resting = ((state.iv[FLAGS] & RESTING) != 0)[order_s]
    assert resting.sum() > 100 and (~resting).sum() > 100
    assert (d_s[:, resting] == 0.0).all() and (d_g[:, resting] == 0.0).all()
    # each rate to 10⁻¹² of its largest value (the two add the same terms in other orders)
    scale = np.abs(d_g[:, ~resting]).max(axis=1, keepdims=True)
    assert (np.abs(d_s[:, ~resting] - d_g[:, ~resting]) <= 1e-12 * scale).all()
