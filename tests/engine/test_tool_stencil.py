"""The rigid tool's conduction from its fixed stencil (engine.tool_stencil), against the gather,
which evaluates each of the tool's pairs from the particles' current positions; the heat it
conserves; and a stencil taken again after the tool has moved (as on a resume), the same."""
import copy

import numpy as np
import pytest

from sphcut_cli.case.load import load_case
from sphcut_cli.engine.cpu import STENCIL, CpuEngine
from sphcut_cli.physics.layout import DT, FLAGS, M, MAT, MAT_CP, PID, T, TOOL, X, Y
from sphcut_cli.scenes import build_scene
from tests.conftest import CASES


def heated_cut(steps):
    """The 13-row quick cut after `steps` steps, its temperatures then roughened by up to 400 K
    (tool and workpiece), and the engine that stepped it."""
    case = load_case(CASES / "ti6al4v-quick.toml", ["workpiece.particles_over_height=13"])
    scene = build_scene(case, None)
    st = scene.state()
    eng = CpuEngine(scene.options)
    eng.prepare(st)
    for k in range(steps):
        eng.step(st, scene.dt, k * scene.dt)
    st.s[T] += np.random.default_rng(7).uniform(0.0, 400.0, st.n)
    return scene, st, eng


def by_id(st, a):
    return a[..., np.argsort(st.iv[PID])]


@pytest.mark.parametrize("blocks", [False, True])
def test_the_tools_heat_rates_are_the_gathers_and_conduction_conserves_heat(blocks):
    scene, st, _ = heated_cut(300)   # the tool has moved 300 steps: its lattice to round-off
    gathered = copy.deepcopy(st)
    eng = CpuEngine(scene.options, blocks=blocks)
    eng.prepare(st)
    eng.rates_at(st)
    assert eng.arrays["spartner"].size > 10 * ((st.iv[FLAGS] & TOOL) != 0).sum() / 2
    reference = CpuEngine(scene.options, gather=True)
    reference.prepare(gathered)
    reference.rates_at(gathered)
    tool = by_id(st, (st.iv[FLAGS] & TOOL) != 0)
    summed, gather = by_id(st, st.d[DT]), by_id(gathered, gathered.d[DT])
    scale = np.abs(gather[tool]).max()
    assert scale > 1e3   # K/s: the roughened tool conducts
    assert np.abs(summed - gather).max() <= 1e-12 * scale
    # conduction moves heat, it makes none: Σ m c dT/dt over every particle is zero (the
    # contact's and the return's heat come in the corrector, not in the rates)
    power = by_id(st, st.s[M] * st.mat[st.iv[MAT], MAT_CP]) * summed
    assert abs(power.sum()) <= 1e-12 * np.abs(power).sum()


def test_a_linear_temperature_conducts_nothing_inside_the_tool():
    """Brookshaw's Laplacian of T = Tr + G x vanishes where a particle's neighbourhood is whole
    (its pairs cancel by the lattice's symmetry); at the tool's faces it does not."""
    scene, st, _ = heated_cut(0)
    st.s[T] = 300.0 + 1e6 * st.s[X]   # 1 K/µm
    eng = CpuEngine(scene.options)
    eng.prepare(st)
    eng.rates_at(st)
    h2 = (2.0 * float(st.num[0]["h"])) ** 2
    tool = (st.iv[FLAGS] & TOOL) != 0
    d2 = (st.s[X, :, None] - st.s[X]) ** 2 + (st.s[Y, :, None] - st.s[Y]) ** 2
    near = d2 < h2
    whole = tool & (near.sum(axis=1) == near[tool][:, tool].sum(axis=1).max()) & \
        ~(near & ~tool).any(axis=1)
    assert whole.sum() > 10
    rate = np.abs(st.d[DT])
    assert rate[tool & ~whole].max() > 1e3   # K/s at the faces
    assert rate[whole].max() <= 1e-9 * rate[tool & ~whole].max()


def test_the_stencil_taken_after_the_tool_has_moved_is_the_first_one():
    """A resumed run takes the stencil again from where the tool stands: from the lattice
    offsets, the same coefficients bit for bit as at the start."""
    _, st, eng = heated_cut(5)
    first = {k: eng.arrays[k].copy() for k in STENCIL}
    _, later_state, later = heated_cut(2000)
    later.prepare(later_state)     # as a resume does
    later.rates_at(later_state)    # the first list build takes the stencil
    for k in STENCIL:
        np.testing.assert_array_equal(later.arrays[k], first[k], err_msg=k)
