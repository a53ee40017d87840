"""The CPU's pair loop (engine.pair_sums): each pair once, added to both particles, in an order
that neither the thread count nor the batch changes; the pair forces equal and opposite."""
import numba
import numpy as np
import pytest

from sphcut_cli.engine.cpu import CpuEngine
from sphcut_cli.engine.chunks import chunk_table
from sphcut_cli.physics.build import PhysicsOptions, make_physics
from sphcut_cli.physics.layout import CASE, DVX, DVY, FIXED_VELOCITY, FLAGS, M, MAT, PID, X, Y
from sphcut_cli.physics.rates import THERMAL_VIEW
from tests.engine.test_cpu_vs_naive import batch


def rates(st, options=PhysicsOptions()):
    eng = CpuEngine(options)
    eng.prepare(st)
    eng.rates_at(st)
    return st.d[:, st.by_id()]


def test_a_case_is_cut_into_two_chunks_of_equal_pair_work():
    """Mechanical particles weigh 1, thermal-only ones a quarter: 144 mechanical particles are
    cut in halves; 80 mechanical then 64 thermal-only ones (work 96) after the first 48."""
    st = batch(1)   # two cases of 144 particles, ids 0–143 and 144–287, in id order
    st.iv[MAT] = 0  # mechanical throughout
    np.testing.assert_array_equal(chunk_table(st.iv, st.mat), [[0, 0, 72], [1, 72, 144],
                                                               [0, 144, 216], [1, 216, 288]])
    st.iv[MAT, 80:144] = 2   # thermal-only
    np.testing.assert_array_equal(chunk_table(st.iv, st.mat)[:2], [[0, 0, 48], [1, 48, 144]])


@pytest.mark.parametrize("correct", [False, True])
def test_the_pair_forces_are_equal_and_opposite(correct):
    """Σ m_i dv_i/dt = 0 over each case of free particles (no contact, nothing held)."""
    st = batch(2)
    st.iv[FLAGS] &= ~FIXED_VELOCITY
    d = rates(st, PhysicsOptions(gradient_correction=correct))
    m = st.s[M, st.by_id()]
    case = st.iv[CASE, st.by_id()]
    for c in (0, 1):
        on = case == c
        for col in (DVX, DVY):
            f = m[on] * d[col, on]
            assert abs(f.sum()) < 1e-12 * np.abs(f).sum()


def test_a_case_has_the_same_rates_bit_for_bit_alone_and_in_a_batch():
    both = rates(batch(3))
    st = batch(3)
    st.keep(st.iv[CASE] == 1)
    alone = rates(st)
    np.testing.assert_array_equal(alone, both[:, 144:])


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two threads")
def test_the_rates_do_not_depend_on_the_thread_count():
    runs, before = [], numba.get_num_threads()
    for threads in (1, 2):
        numba.set_num_threads(threads)
        try:
            runs.append(rates(batch(4)))
        finally:
            numba.set_num_threads(before)
    np.testing.assert_array_equal(runs[0], runs[1])


@pytest.mark.parametrize("b_mechanical", [False, True])
def test_a_pair_with_a_thermal_only_particle_reads_only_the_thermal_view(b_mechanical):
    """physics.rates.THERMAL_VIEW, the entries the pair loop copies for a thermal-only
    particle's neighbours: with every other entry of the neighbour's view NaN, the pair's heat
    terms are the same, bit for bit, and all its other terms are zero (the loop adds only the
    heat)."""
    ph = make_physics(PhysicsOptions(contact=True))
    h = 1.5e-5
    pc = (h, 1 / h, 4 * h * h, 1.0, 1.0, 1 / 2.0e9, 4.0, 0.15)
    a = (0.0, 0.0, 1.0, 2.0, 15250.0, 400.0, 3e-6, 2e-10, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
         88.0, False) + (0.0,) * 10
    b = (1e-5, 2e-6, 3.0, -1.0, 4430.0, 900.0, 1e-6, 2.2e-10, 5000.0, 1e3, 2e3, 3e3, 4.0, 5.0,
         6.0, 7.3, b_mechanical) + (0.0,) * 10
    nan_b = tuple(v if f in THERMAL_VIEW else (v if f == 16 else np.nan)
                  for f, v in enumerate(b))
    dx, dy = -1e-5, -2e-6
    exact = ph.pair_increments(a, b, dx, dy, dx * dx + dy * dy, pc)
    blind = ph.pair_increments(a, nan_b, dx, dy, dx * dx + dy * dy, pc)
    assert (exact[0][8], exact[1][8]) == (blind[0][8], blind[1][8])
    heat_a, heat_b = exact[0][8], exact[1][8]   # equal and opposite flux: ρc dT/dt V balance
    assert heat_a != 0.0 and heat_a * a[7] == pytest.approx(-heat_b * b[7], rel=1e-12)
    assert all(v == 0.0 for side in exact for k, v in enumerate(side) if k != 8)


def test_each_particle_walks_its_neighbours_of_higher_id_within_the_list_radius_in_id_order():
    """The walk lists (engine.chunks.walk_lists) against a brute-force search: for every
    particle, the particles of its own case with a higher id closer than 2h + skin, by id,
    stored chunk by chunk in id order. Two cases on one lattice, the particles in cell order."""
    st = batch(5)
    eng = CpuEngine(PhysicsOptions())
    eng.prepare(st)
    eng.rates_at(st)   # builds the lists (and sorts the particles by cell)
    a = eng.arrays
    r2list = eng.lists.r2list
    pid, case = st.iv[PID], st.iv[CASE]
    at = {int(p): k for k, p in enumerate(pid)}
    w = 0
    for layer, first, end in a["items"]:
        for p in range(first, end):
            i = at[p]
            assert a["wbeg"][p] == w   # the chunk's particles stored one after the other
            d2 = (st.s[X] - st.s[X, i]) ** 2 + (st.s[Y] - st.s[Y, i]) ** 2
            near = (d2 < r2list) & (case == case[i]) & (pid > p)
            expect = np.sort(pid[near])
            got = pid[a["wlist"][a["wbeg"][p]:a["wend"][p]]]
            np.testing.assert_array_equal(got, expect)
            w = a["wend"][p]
    assert w == sum(np.count_nonzero(pid[eng.arrays["nlist"][a["nstart"][i]:a["nstart"][i + 1]]]
                                     > pid[i]) for i in range(st.n))


def test_a_pair_reads_no_position_of_its_neighbours_view():
    """The blocks copy a neighbour's view without its position (entries 0 and 1): the pair
    reads the offset (dx, dy) instead. With the neighbour's position NaN, every term is the
    same bit for bit, with and without the gradient correction."""
    h = 1.5e-5
    pc = (h, 1 / h, 4 * h * h, 1.0, 1.0, 1 / 2.0e9, 4.0, 0.15)
    rows = (1.0e-3, -2.0e-3, 1e-3, 2e-3, -3e-3, 4e-3)
    a = (0.0, 0.0, 1.0, 2.0, 4430.0, 400.0, 1e-6, 2.2e-10, 5000.0, -1e3, 4e2, 2e3, 1.0, 0.5,
         -2.0, 7.3, True, 1.1, 0.1, -0.1, 0.9) + rows
    b = (1e-5, 2e-6, 3.0, -1.0, 4420.0, 900.0, 1e-6, 2.3e-10, 5100.0, 1e3, 2e3, 3e3, 4.0, 5.0,
         6.0, 7.3, True, 0.9, -0.2, 0.05, 1.2) + rows[::-1]
    nan_b = (np.nan, np.nan) + b[2:]
    dx, dy = -1e-5, -2e-6
    for correct in (False, True):
        ph = make_physics(PhysicsOptions(gradient_correction=correct))
        exact = ph.pair_increments(a, b, dx, dy, dx * dx + dy * dy, pc)
        blind = ph.pair_increments(a, nan_b, dx, dy, dx * dx + dy * dy, pc)
        assert exact == blind
        assert all(np.isfinite(v) for side in exact for v in side)
        assert exact[0][4] != 0.0   # the pair does push
