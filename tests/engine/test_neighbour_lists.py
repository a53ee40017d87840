"""The neighbour lists (Verlet 1967) against brute force: a list holds exactly the pairs within
2h + skin; while no particle has moved half the skin, every pair within 2h is on it; a cut whose
lists are kept for many steps advances as one whose lists are rebuilt every step."""
import copy

import numpy as np
import pytest

from sphcut_cli.bench.agreement import relative_differences
from sphcut_cli.case.load import load_case
from sphcut_cli.engine.cpu import CpuEngine
from sphcut_cli.engine.state import Grid, State
from sphcut_cli.physics.build import PhysicsOptions
from sphcut_cli.physics.layout import CELL, PID, X, Y
from sphcut_cli.physics.records import NUMERICS, record
from sphcut_cli.scenes import build_scene
from sphcut_cli.scenes.common import material_row
from tests.conftest import CASES

DX, H, SKIN = 1.0, 1.5, 0.3


def cloud(seed, n=500, cases=2):
    """A jittered lattice of n particles in each of `cases` cases sharing one box."""
    rng = np.random.default_rng(seed)
    side = int(np.ceil(np.sqrt(n)))
    gx, gy = np.meshgrid(np.arange(side), np.arange(side))
    x0, y0 = gx.ravel()[:n] * DX, gy.ravel()[:n] * DX
    x = np.concatenate([x0 + rng.uniform(-0.3, 0.3, n) for _ in range(cases)])
    y = np.concatenate([y0 + rng.uniform(-0.3, 0.3, n) for _ in range(cases)])
    case = np.repeat(np.arange(cases), n)
    m = x.size
    num = record(NUMERICS, h=H, dx=DX, skin=SKIN)
    mat = np.array([material_row(1.0, conductivity=1.0, specific_heat=1.0, mechanical=False)])
    grid = Grid.covering(-1.0, -1.0, side + 1.0, side + 1.0, 2 * H, cases)
    return State.from_particles(x, y, 0 * x, 0 * x, np.ones(m), np.ones(m), np.zeros(m),
                                np.zeros(m, int), np.zeros(m, int), case, mat, num, grid)


def built(st):
    eng = CpuEngine(PhysicsOptions(mechanics=False, plasticity=False, artificial_stress=False))
    eng.prepare(st)
    eng.rebuild(st, 0.0, 0.0)
    return eng


def listed_pairs(eng, st):
    a = eng.arrays
    return {(i, int(j)) for i in range(st.n)
            for j in a["nlist"][a["nstart"][i]:a["nstart"][i + 1]]}


def pairs_within(st, radius):
    x, y, case = st.s[X], st.s[Y], st.iv[0]
    d2 = (x[:, None] - x[None, :]) ** 2 + (y[:, None] - y[None, :]) ** 2
    close = (d2 < radius ** 2) & (case[:, None] == case[None, :])
    np.fill_diagonal(close, False)
    return set(zip(*map(lambda a: a.tolist(), np.nonzero(close))))


def test_the_build_orders_each_cell_and_each_list_by_particle_id():
    st = cloud(3)
    rng = np.random.default_rng(3)
    st.keep(rng.permutation(st.n))          # memory order unlike id order
    ids_before = np.sort(st.iv[PID])
    eng = built(st)
    cell, pid = st.iv[CELL], st.iv[PID]
    assert (np.diff(cell) >= 0).all()                       # cells contiguous, in cell order
    same = np.diff(cell) == 0
    assert (np.diff(pid)[same] > 0).all()                   # ids ascending within a cell
    assert (np.sort(pid) == ids_before).all()               # a permutation of the particles
    a = eng.arrays
    for i in range(st.n):
        ids = pid[a["nlist"][a["nstart"][i]:a["nstart"][i + 1]]]
        assert (np.diff(ids) > 0).all()


@pytest.mark.parametrize("seed", [1, 2])
def test_the_lists_are_exactly_the_pairs_within_2h_plus_the_skin(seed):
    st = cloud(seed)
    eng = built(st)
    assert eng.lists.radius == pytest.approx(2 * H + SKIN)
    assert listed_pairs(eng, st) == pairs_within(st, 2 * H + SKIN)


def test_after_drifts_under_half_the_skin_no_pair_within_2h_is_missing():
    st = cloud(3)
    eng = built(st)
    listed = listed_pairs(eng, st)
    rng = np.random.default_rng(4)
    angle = rng.uniform(0, 2 * np.pi, st.n)
    step = 0.999 * SKIN / 2 * rng.uniform(0.5, 1.0, st.n)
    st.s[X] += step * np.cos(angle)
    st.s[Y] += step * np.sin(angle)
    from sphcut_cli.engine.neighbours import max_drift2
    assert not eng.lists.drifted(max_drift2(st.s, eng.arrays["xref"]))
    assert pairs_within(st, 2 * H) <= listed
    xref = eng.arrays["xref"]
    st.s[X, 0], st.s[Y, 0] = xref[0, 0] + 1.01 * SKIN / 2, xref[1, 0]   # one past half the skin
    assert eng.lists.drifted(max_drift2(st.s, xref))


def test_a_cut_with_kept_lists_advances_as_one_rebuilt_every_step():
    tiny = ["workpiece.length_mm=0.25", "workpiece.height_mm=0.1",
            "workpiece.particles_over_height=7", "cut.depth_mm=0.07", "cut.length_mm=0.04"]
    states, builds = {}, {}
    for skin in (0.0, 0.2):
        scene = build_scene(load_case(CASES / "ti6al4v-quick.toml",
                                      tiny + [f"numerics.neighbour_skin_over_dx={skin}"]))
        st = copy.deepcopy(scene.state())
        st.tool[0]["tip_x0"] += 3.0 * scene.dx   # in contact from the first step
        eng = CpuEngine(scene.options)
        eng.prepare(st)
        for k in range(300):
            eng.step(st, scene.dt, k * scene.dt)
        states[skin], builds[skin] = st, eng.lists.builds
    assert builds[0.0] == 300 and builds[0.2] < 200
    diff = relative_differences(states[0.0], states[0.2])
    for k in ("s", "d", "cont"):
        assert diff[k] < 1e-9, (k, diff[k])
