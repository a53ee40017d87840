"""The rigid tool's own heat conduction as a fixed stencil, for the CPU's pair sums.

The tool's particles keep their lattice (they move as one body) and their density and mass, so
each pair of two of them conducts heat with a coefficient that never changes: the pair's
Brookshaw term (physics.rates.pair_increments) is c (T_a − T_b), c that term at T_a − T_b = 1.
The coefficients are taken once, from the pair's lattice offset (a whole number of spacings,
the same after a resume), and each step adds c (T_a − T_b) to both particles' heat sums; the
walk lists leave such pairs out (engine.chunks.walk_lists). A tool particle's pairs cost the walk
some 0.6 of a workpiece particle's (kernel, reciprocals and heat in its blocks); from the
stencil a multiply–add each.

The gather (the CUDA engine's summation, and the CPU's reference) evaluates the same pairs from
their current positions, which the integration keeps on the lattice to round-off.
"""
import math
from functools import lru_cache

import numpy as np
from numba import njit

from ..physics.build import make_physics, rates_build
from ..physics.layout import FLAGS, PID, SUM_HEAT, SUM_MIN_R2, T, TOOL, X, Y
from .compile_cache import keyed

NO_PAIR = 1e30   # a particle's nearest tool neighbour where it has none


def uses_tool_stencil(options):
    """Whether a build sums the tool's pairs by the stencil: not where a mirror ghost shows heat
    conduction another temperature than the particle's own (physics.ghosts)."""
    return not options.mirror_ghosts


def empty_stencil(n_id):
    """(beg, end, partner, coef_a, coef_b, near2) of no pairs, for ids 0 … n_id − 1."""
    return (np.zeros(n_id, dtype=np.int64), np.zeros(n_id, dtype=np.int64),
            np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0), np.full(n_id, NO_PAIR))


def build_tool_stencil(options, s, aux, iv, mat, num, nstart, nlist, where):
    """The stencil of every tool pair closer than 2h (from the neighbour lists of the state as
    it stands after a predictor, whose pair terms V = m/ρ the coefficients read), by id: pair k
    of particle id p (p < its partner's id) is partner[beg[p] + k]."""
    count, fill = _makers(rates_build(options))
    n_id = where.shape[0]
    pairs = np.zeros(n_id, dtype=np.int64)
    count(s, iv, nstart, nlist, num, pairs)
    end = np.cumsum(pairs)    # the rows in id order, whatever the particles' order in memory
    beg = end - pairs
    total = int(end[-1]) if n_id else 0
    partner = np.zeros(total, dtype=np.int64)
    coef_a, coef_b = np.zeros(total), np.zeros(total)
    near2 = np.full(n_id, NO_PAIR)
    fill(s, aux, iv, mat, num, nstart, nlist, beg, partner, coef_a, coef_b, near2)
    return beg, end, partner, coef_a, coef_b, near2


@lru_cache(maxsize=None)
def _makers(options):
    ph = make_physics(options)
    F = ph.F
    one, zero = F(1.0), F(0.0)
    pair_constants, pair_view, pair_increments = (ph.pair_constants, ph.pair_view,
                                                  ph.pair_increments)

    @njit(inline="always", cache=False)
    def lattice_offset(i, j, s, num):
        """r_ij = x_i − x_j as whole lattice spacings, and r² (as physics.rates.pair_offset gives
        them, in F) [m, m²]."""
        dl = num[0].dx
        dx = F(math.floor((s[X, i] - s[X, j]) / dl + 0.5) * dl)
        dy = F(math.floor((s[Y, i] - s[Y, j]) / dl + 0.5) * dl)
        return dx, dy, dx * dx + dy * dy

    @njit(inline="always", cache=False)
    def tool_neighbour(i, j, s, iv, r2max, num):
        """Whether j is a tool neighbour of tool particle i closer than 2h, and their lattice
        offset (lattice_offset)."""
        dx, dy, r2 = lattice_offset(i, j, s, num)
        return (iv[FLAGS, j] & TOOL) != 0 and r2 < r2max, dx, dy, r2

    # error_model "numpy" as the engine's loops: the pair constants of a scene without
    # artificial stress hold 1/W(Δp) = 1/0 (infinite, and never read)
    @njit(cache=False, error_model="numpy")
    def count(s, iv, nstart, nlist, num, pairs):
        r2max = pair_constants(num)[2]
        for i in range(iv.shape[1]):
            if iv[FLAGS, i] & TOOL:
                n = 0
                for k in range(nstart[i], nstart[i + 1]):
                    j = nlist[k]
                    n += tool_neighbour(i, j, s, iv, r2max, num)[0] and iv[PID, j] > iv[PID, i]
                pairs[iv[PID, i]] = n

    @njit(inline="always", cache=False)
    def at_temperature(v, T_v):
        """A pair_view with its temperature set to T_v."""
        return (v[0], v[1], v[2], v[3], v[4], T_v, v[6], v[7], v[8], v[9], v[10], v[11], v[12],
                v[13], v[14], v[15], v[16], v[17], v[18], v[19], v[20], v[21], v[22], v[23],
                v[24], v[25], v[26])

    @njit(cache=False, error_model="numpy")
    def fill(s, aux, iv, mat, num, nstart, nlist, beg, partner, coef_a, coef_b, near2):
        pc = pair_constants(num)
        r2max = pc[2]
        for i in range(iv.shape[1]):
            if not iv[FLAGS, i] & TOOL:
                continue
            p = iv[PID, i]
            w = beg[p]
            a = at_temperature(pair_view(i, s, aux, iv, mat), one)
            for k in range(nstart[i], nstart[i + 1]):
                j = nlist[k]
                near, dx, dy, r2 = tool_neighbour(i, j, s, iv, r2max, num)
                if not near:
                    continue
                near2[p] = min(near2[p], r2)
                if iv[PID, j] <= p:
                    continue
                to_a, to_b = pair_increments(a, at_temperature(pair_view(j, s, aux, iv, mat),
                                                               zero), dx, dy, r2, pc)
                partner[w] = iv[PID, j]
                coef_a[w] = to_a[SUM_HEAT]
                coef_b[w] = to_b[SUM_HEAT]
                w += 1

    return keyed(count, "tool_stencil.count", options), keyed(fill, "tool_stencil.fill", options)


def make_apply(F):
    """apply(c, first, end_id, where, s, acc, beg, end, partner, coef_a, coef_b, near2): the
    stencil's terms of the ids first … end_id − 1 of one chunk into layer c of the sums, in id
    order, both sides of each pair (to be inlined into the chunk's walk)."""

    @njit(inline="always", cache=False)
    def apply(c, first, end_id, where, s, acc, beg, end, partner, coef_a, coef_b, near2):
        for p in range(first, end_id):
            if near2[p] == NO_PAIR:
                continue
            i = where[p]
            T_i = F(s[T, i])
            heat = acc[c, i, SUM_HEAT]
            for k in range(beg[p], end[p]):
                j = where[partner[k]]
                dT = T_i - F(s[T, j])
                heat += coef_a[k] * dT
                acc[c, j, SUM_HEAT] += coef_b[k] * dT
            acc[c, i, SUM_HEAT] = heat
            acc[c, i, SUM_MIN_R2] = min(acc[c, i, SUM_MIN_R2], near2[p])

    return apply
