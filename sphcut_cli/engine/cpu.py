"""CPU engine: thin numba prange launchers over the shared per-particle physics bodies."""
from functools import lru_cache

import numpy as np
from numba import njit, prange

from ..physics.build import PhysicsOptions, make_physics
from ..physics.layout import (
    M, MAT, MAT_G, MAT_K, MAT_MECHANICAL, MAT_RHO0, RHO, SXX, SXY, SYY, SZZ,
)
from . import neighbours

OPTS = dict(parallel=True, cache=False, error_model="numpy", boundscheck=False)


@lru_cache(maxsize=None)
def make_cpu_kernels(options: PhysicsOptions):
    ph = make_physics(options)
    predict_i, rates_i, correct_i, contact_i = ph.predict_i, ph.rates_i, ph.correct_i, ph.contact_i
    moments_i, ghost_i = ph.moments_i, ph.ghost_i
    image_velocity_i, image_reaction_i = ph.image_velocity_i, ph.image_reaction_i

    @njit(**OPTS)
    def predict(s, s0, d, aux, iv, mat, num, dt):
        for i in prange(s.shape[1]):
            predict_i(i, s, s0, d, aux, iv, mat, num, dt)

    @njit(**OPTS)
    def moments(s, aux, iv, start, grid, mat, num):
        for i in prange(s.shape[1]):
            moments_i(i, s, aux, iv, start, grid, mat, num)

    @njit(**OPTS)
    def ghosts(s, aux, iv, where):
        for i in prange(s.shape[1]):
            ghost_i(i, s, aux, iv, where)

    @njit(**OPTS)
    def image_velocities(s, iv, where):
        for i in prange(s.shape[1]):
            image_velocity_i(i, s, iv, where)

    @njit(**OPTS)
    def image_reactions(s, d, aux, iv, where):
        for i in prange(s.shape[1]):
            image_reaction_i(i, s, d, aux, iv, where)

    @njit(**OPTS)
    def rates(s, aux, cont, iv, start, grid, mat, num, d):
        for i in prange(s.shape[1]):
            rates_i(i, s, aux, cont, iv, start, grid, mat, num, d)

    @njit(**OPTS)
    def correct(s, s0, d, iv, mat, num, dt):
        for i in prange(s.shape[1]):
            correct_i(i, s, s0, d, iv, mat, num, dt)

    @njit(**OPTS)
    def contact(s, cont, iv, mat, tool, cases, t, dt):
        for i in prange(s.shape[1]):
            contact_i(i, s, cont, iv, mat, tool, cases, t, dt)

    elastic_energy_density, pressure, von_mises = (ph.elastic_energy_density, ph.pressure,
                                                   ph.von_mises)

    @njit(**OPTS)
    def derived(s, iv, mat, out):
        """out = (p [Pa], von Mises [Pa], elastic energy [J/m]) per particle, for output."""
        for i in prange(s.shape[1]):
            m = iv[MAT, i]
            if mat[m, MAT_MECHANICAL] < 0.5:
                out[0, i] = out[1, i] = out[2, i] = 0.0
                continue
            p = pressure(s[RHO, i], mat[m, MAT_RHO0], mat[m, MAT_K])
            out[0, i] = p
            out[1, i] = von_mises(s[SXX, i], s[SXY, i], s[SYY, i], s[SZZ, i])
            out[2, i] = s[M, i] / s[RHO, i] * elastic_energy_density(
                p, mat[m, MAT_K], s[SXX, i], s[SXY, i], s[SYY, i], s[SZZ, i], mat[m, MAT_G])

    return (predict, moments, ghosts, image_velocities, image_reactions, rates, correct, contact,
            derived)


class CpuEngine:
    """Advances a host State with numba-parallel loops (NUMBA_NUM_THREADS threads)."""

    name = "cpu"

    def __init__(self, options: PhysicsOptions):
        self.options = options
        (self.predict, self.moments, self.ghosts, self.image_velocities, self.image_reactions,
         self.rates, self.correct, self.contact, self._derived) = make_cpu_kernels(options)

    def prepare(self, state):
        n, g = state.n, state.grid
        self.gi, self.gf = g.int_params(), g.float_params()
        self.start = np.zeros(g.cells_per_case * g.n_cases + 1, dtype=np.int64)
        self.cursor = np.zeros(g.cells_per_case * g.n_cases, dtype=np.int64)
        self.perm = np.zeros(n, dtype=np.int64)
        self.where = np.zeros(n, dtype=np.int64)
        self.spare = {k: np.empty_like(getattr(state, k)) for k in ("s", "d", "cont", "iv")}

    def sort(self, state):
        neighbours.assign_cells(state.s, state.iv, self.gf, self.gi)
        neighbours.counting_sort(state.iv, self.start, self.perm, self.cursor)
        for k, buf in self.spare.items():
            cur = getattr(state, k)
            neighbours.reorder(cur, self.perm, buf)
            setattr(state, k, buf)
            self.spare[k] = cur
        if self.options.mirror_ghosts or self.options.image_ghosts:
            neighbours.index_by_id(state.iv, self.where)

    def step(self, state, dt, t=0.0):
        """One midpoint predictor–corrector step from t to t + dt of every case in the batch,
        then the tool contact at t + dt (its forces act in the next step)."""
        self.sort(state)
        self.predict(state.s, state.s0, state.d, state.aux, state.iv, state.mat, state.num, dt)
        if self.options.gradient_correction:
            self.moments(state.s, state.aux, state.iv, self.start, self.gi, state.mat, state.num)
        if self.options.mirror_ghosts:
            self.ghosts(state.s, state.aux, state.iv, self.where)
        if self.options.image_ghosts:
            self.image_velocities(state.s, state.iv, self.where)
        self.rates(state.s, state.aux, state.cont, state.iv, self.start, self.gi, state.mat,
                   state.num, state.d)
        if self.options.image_ghosts:
            self.image_reactions(state.s, state.d, state.aux, state.iv, self.where)
        self.correct(state.s, state.s0, state.d, state.iv, state.mat, state.num, dt)
        if self.options.contact:
            self.contact(state.s, state.cont, state.iv, state.mat, state.tool, state.cases,
                         t + dt, dt)

    def host(self, state):
        return state

    def derived(self, state):
        """(p, von Mises, elastic energy) per particle of the current state (output rows only)."""
        out = np.empty((3, state.n))
        self._derived(state.s, state.iv, state.mat, out)
        return out
