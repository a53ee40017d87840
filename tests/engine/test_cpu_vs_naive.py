"""The CPU engine's rates, each pair summed once (its own way) and gathered from both sides (the
CUDA engine's way), equal the O(N²) NumPy oracle (tests/naive.py) on a disordered batch."""
import numpy as np
import pytest

from sphcut_cli.engine.cpu import CpuEngine
from sphcut_cli.engine.pair_sums import BLOCK
from sphcut_cli.engine.state import Grid, State
from sphcut_cli.physics.build import PhysicsOptions
from sphcut_cli.physics.layout import (
    CASE, DRHO, DSXX, DSXY, DSYY, DSZZ, DT, DVX, DVY, DWAS, DWVISC, DX, DY, FIXED_TEMPERATURE,
    FIXED_VELOCITY, FLAGS, PID, RESTING, SXX, SXY, SYY, SZZ, X, Y,
)
from sphcut_cli.physics.records import NUMERICS, record
from sphcut_cli.scenes.common import material_row
from tests import naive

RATES = dict(dx=DX, dy=DY, dvx=DVX, dvy=DVY, drho=DRHO, dsxx=DSXX, dsxy=DSXY, dsyy=DSYY,
             dszz=DSZZ, dT=DT, dwvisc=DWVISC, dwas=DWAS)


def batch(seed=1, h_over_dx=1.5, exponent=4.0):
    """Two cases on the same jittered lattice (they overlap in space but must not interact),
    two mechanical materials and one thermal-only one, some fixed particles."""
    rng = np.random.default_rng(seed)
    dx = 1e-3
    g = np.arange(12) * dx
    X, Y = [a.ravel() for a in np.meshgrid(g, g)]
    x = np.concatenate([X, X]) + rng.uniform(-0.2, 0.2, 2 * X.size) * dx
    y = np.concatenate([Y, Y]) + rng.uniform(-0.2, 0.2, 2 * X.size) * dx
    n = x.size
    case = np.repeat([0, 1], X.size)
    material = rng.integers(0, 3, n)
    mat = np.array([material_row(1000.0, 2e6, 0.3, 1.0, 500.0),
                    material_row(3000.0, 5e6, 0.25, 4.0, 300.0),
                    material_row(8000.0, conductivity=20.0, specific_heat=400.0,
                                 mechanical=False)])
    flags = np.where(rng.uniform(size=n) < 0.1, FIXED_VELOCITY, 0) | \
        np.where(rng.uniform(size=n) < 0.1, FIXED_TEMPERATURE, 0)
    rho = mat[material, 0] * rng.uniform(0.98, 1.02, n)
    num = record(NUMERICS, h=h_over_dx * dx, dx=dx, viscosity_alpha=1.0, viscosity_beta=1.0,
                 stress_epsilon=0.3, stress_exponent=exponent,
                 kernel_at_dx=naive.kernel(np.array(dx), h_over_dx * dx)[0], xsph=0.5,
                 return_rtol=1e-10, return_max_iterations=50)
    grid = Grid.covering(-3 * dx, -3 * dx, 15 * dx, 15 * dx, 3 * dx, 2)
    st = State.from_particles(x, y, rng.normal(0, 1, n), rng.normal(0, 1, n), rho,
                              mat[material, 0] * dx * dx, rng.uniform(300, 900, n), material,
                              flags, case, mat, num, grid)
    for col in (SXX, SXY, SYY):
        st.s[col] = rng.normal(0, 1e5, n)
    st.s[SZZ] = -(st.s[SXX] + st.s[SYY])
    return st


def to_naive(st):
    s, iv, mat = st.s, st.iv, st.mat
    m = mat[iv[1]]
    return dict(x=s[0], y=s[1], vx=s[2], vy=s[3], rho=s[4], sxx=s[5], sxy=s[6], syy=s[7],
                szz=s[8], T=s[9], m=s[12], K=m[:, 1], G=m[:, 2], k=m[:, 3], cp=m[:, 4],
                rho0=m[:, 0], mech=m[:, 15] > 0.5, case=iv[0],
                fixed_v=(iv[2] & FIXED_VELOCITY) > 0)


def cpu_rates(st, options, gather=False, blocks=None):
    """st with its rates (st.d) from one predictor (dt = 0), list build and rate evaluation."""
    eng = CpuEngine(options, gather=gather, blocks=blocks)
    eng.prepare(st)
    eng.rates_at(st)
    return st


# the pair sums on every build; the gather (the CUDA engine's summation, which the simulator
# tests also hold to the CPU) on the plain and on the corrected, shifted build; a wide kernel
# (h = 3 dx: some 56 neighbours of higher id, more than the pair loop's block of 32) with an
# exponent other than Gray's usual 4, summed in blocks
@pytest.mark.parametrize("seed,correct,shifted,gather,h_over_dx,n", [
    (1, False, False, False, 1.5, 4.0), (2, False, False, False, 1.5, 4.0),
    (1, True, False, False, 1.5, 4.0), (3, False, True, False, 1.5, 4.0),
    (3, True, True, False, 1.5, 4.0), (1, False, False, True, 1.5, 4.0),
    (3, True, True, True, 1.5, 4.0), (4, False, False, False, 3.0, 3.0)])
def test_cpu_rates_match_the_naive_oracle(seed, correct, shifted, gather, h_over_dx, n):
    # the small batches sum one pair at a time; the wide one in blocks
    st = cpu_rates(batch(seed, h_over_dx, n), PhysicsOptions(gradient_correction=correct,
                                                             shifted_artificial_stress=shifted),
                   gather, blocks=h_over_dx > 2)
    ref = naive.rates(to_naive(st), dict(h=st.num[0]["h"], alpha=1.0, beta=1.0, eps=0.3, n=n,
                                         wdx=st.num[0]["kernel_at_dx"], xsph=0.5, shifted=shifted),
                      correct=correct)
    for name, col in RATES.items():
        scale = np.abs(ref[name]).max() + 1e-300
        np.testing.assert_allclose(st.d[col], ref[name], rtol=1e-9, atol=1e-11 * scale,
                                   err_msg=name)
    if h_over_dx > 2:   # the block did fill: some particle has more pairs of higher id
        x, y, case, pid = st.s[X], st.s[Y], st.iv[CASE], st.iv[PID]
        close = ((x[:, None] - x) ** 2 + (y[:, None] - y) ** 2 < 4 * st.num[0]["h"] ** 2) \
            & (case[:, None] == case) & (pid[None, :] > pid[:, None])
        assert close.sum(axis=1).max() > BLOCK


@pytest.mark.parametrize("n", [3.0, 4.0])   # 4: Gray's usual exponent, a constant in the blocks
def test_the_blocks_give_the_sums_of_one_pair_at_a_time_bit_for_bit(n):
    options = PhysicsOptions()
    ones = cpu_rates(batch(4, 3.0, n), options, blocks=False)
    blocked = cpu_rates(batch(4, 3.0, n), options, blocks=True)
    np.testing.assert_array_equal(blocked.d[:, blocked.by_id()], ones.d[:, ones.by_id()])


def test_sort_keeps_every_particle_once():
    st = batch(3)
    eng = CpuEngine(PhysicsOptions())
    eng.prepare(st)
    eng.sort_by_cell(st, 0.0, 0.0)
    assert sorted(st.iv[PID]) == list(range(st.n))
    cells = st.iv[4]
    assert np.all(np.diff(cells) >= 0)


@pytest.mark.parametrize("blocks,h_over_dx", [(False, 1.5), (True, 3.0)])
def test_particles_at_rest_have_no_rates_and_the_others_the_oracles(blocks, h_over_dx):
    """A particle at rest (layout.RESTING) is neither advanced nor given rates, but the particles
    that move sum their pairs with it as with any other: their rates are the oracle's over every
    pair, the pairs of two resting particles (left out by the pair sums) included."""
    st = batch(5, h_over_dx)
    resting = np.random.default_rng(7).uniform(size=st.n) < 0.4
    st.iv[FLAGS] |= np.where(resting, RESTING, 0)
    st = cpu_rates(st, PhysicsOptions(), blocks=blocks)
    resting = (st.iv[FLAGS] & RESTING) != 0
    ref = naive.rates(to_naive(st), dict(h=st.num[0]["h"], alpha=1.0, beta=1.0, eps=0.3, n=4.0,
                                         wdx=st.num[0]["kernel_at_dx"], xsph=0.5), correct=False)
    x, y, case = st.s[X], st.s[Y], st.iv[CASE]
    close = ((x[:, None] - x) ** 2 + (y[:, None] - y) ** 2 < 4 * st.num[0]["h"] ** 2) \
        & (case[:, None] == case) & ~np.eye(st.n, dtype=bool)
    assert (close & resting[:, None] & resting[None, :]).any()   # pairs left out exist
    assert 0.3 * st.n < resting.sum() < 0.5 * st.n
    for name, col in RATES.items():
        if name in ("dx", "dy"):   # a resting particle's own velocity is not its rate either
            assert np.abs(ref[name][resting]).max() > 0, name
        scale = np.abs(ref[name]).max() + 1e-300
        assert (st.d[col, resting] == 0.0).all(), name
        np.testing.assert_allclose(st.d[col, ~resting], ref[name][~resting], rtol=1e-9,
                                   atol=1e-11 * scale, err_msg=name)
