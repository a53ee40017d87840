"""The CPU's neighbour loop: each pair evaluated once and added to both its particles.

A pair's terms (physics.rates.pair_increments) cost as much as everything else in a step; the
gather (rates_i, the GPU's way) evaluates each twice, once from either side. Adding a pair to the
other particle too is a scatter, which threads may only do on sums no other thread touches: each
case's particles are split by id into CHUNKS chunks, a chunk is walked by one thread in id order
and adds into its own layer acc[chunk] of the sums, and rates_finish_i adds the layers in chunk
order. Every sum then adds the same terms in the same order whatever the thread count, the batch
or the particles' places in memory: a run's numbers stay those of the run alone, resumed or not.
"""
from functools import lru_cache

import numpy as np
from numba import njit, prange

from ..physics.build import PhysicsOptions, make_physics
from ..physics.layout import CASE, MAT, MAT_MECHANICAL, N_SUMS, PID, SUM_MIN_R2

# chunks per case: two threads' work for a single run; a fixed number (not the thread count),
# so that the sums' order, and so the numbers, do not depend on the machine
CHUNKS = 2
# what a particle's pairs cost beside a mechanical particle's, for splitting a case into chunks
# of equal work: a thermal-only particle (the tool's) sums heat conduction alone
THERMAL_ONLY_WEIGHT = 0.25


def chunk_table(iv, mat):
    """items[k] = (layer, first id, end id) of every chunk of every case in the batch: each case's
    ids (consecutive) cut where the chunks' pair work, weighed by material, is equal. The cuts
    depend on the case's particles alone, so not on the batch or on when a run was resumed."""
    items = []
    for c in np.unique(iv[CASE]):
        on = iv[CASE] == c
        ids = iv[PID, on]
        lo, n = int(ids.min()), int(ids.max()) + 1 - int(ids.min())
        assert n == ids.size, "a case's particle ids are consecutive"
        weight = np.empty(n)
        weight[ids - lo] = np.where(mat[iv[MAT, on], MAT_MECHANICAL] > 0.5, 1.0,
                                    THERMAL_ONLY_WEIGHT)
        work = np.cumsum(weight)
        # chunk k ends after the shortest prefix holding k/CHUNKS of the work
        cuts = [0] + [int(np.searchsorted(work, k * work[-1] / CHUNKS)) + 1
                      for k in range(1, CHUNKS)] + [n]
        for k in range(CHUNKS):
            items.append((k, lo + cuts[k], lo + cuts[k + 1]))
    return np.array(items, dtype=np.int64).reshape(-1, 3)


def empty_sums(n_id):
    """acc[chunk, particle, sum] as rates_finish_i leaves it: zeros, the smallest r² at 1e30."""
    acc = np.zeros((CHUNKS, n_id, N_SUMS))
    acc[:, :, SUM_MIN_R2] = 1e30
    return acc


@lru_cache(maxsize=None)
def make_pair_sums(options: PhysicsOptions):
    """The compiled pair loop of one physics build: pair_sums(items, where, s, aux, iv, nstart,
    nlist, mat, num, acc) adds every listed pair closer than 2h into acc (engine particle index)."""
    ph = make_physics(options)
    pair_constants, pair_view, pair_offset, pair_increments = (
        ph.pair_constants, ph.pair_view, ph.pair_offset, ph.pair_increments)

    # the chunk's walk is its own function: the parallel loop's array analysis would take the
    # pair terms' tuples for shapes
    @njit(cache=False, error_model="numpy", boundscheck=False)
    def walk_chunk(c, first, end_id, where, s, aux, iv, nstart, nlist, mat, pc, acc):
        r2max = pc[2]
        for pid in range(first, end_id):
            i = where[pid]
            a = pair_view(i, s, aux, iv, mat)
            xi, yi = a[0], a[1]
            end = nstart[i + 1]
            k0, k1 = nstart[i], end   # the first neighbour of higher id: lists are in id order
            while k0 < k1:
                km = (k0 + k1) // 2
                if iv[PID, nlist[km]] < pid:
                    k0 = km + 1
                else:
                    k1 = km
            lxx, lxy, lyx, lyy = acc[c, i, 0], acc[c, i, 1], acc[c, i, 2], acc[c, i, 3]
            ax, ay, xsx, xsy = acc[c, i, 4], acc[c, i, 5], acc[c, i, 6], acc[c, i, 7]
            heat, visc, work = acc[c, i, 8], acc[c, i, 9], acc[c, i, 10]
            mind2 = acc[c, i, SUM_MIN_R2]
            for k in range(k0, end):
                j = nlist[k]
                dx, dy, r2 = pair_offset(xi, yi, s, j)
                if r2 >= r2max:
                    continue
                mind2 = min(mind2, r2)
                to_i, to_j = pair_increments(a, pair_view(j, s, aux, iv, mat), dx, dy, r2, pc)
                lxx += to_i[0]
                lxy += to_i[1]
                lyx += to_i[2]
                lyy += to_i[3]
                ax += to_i[4]
                ay += to_i[5]
                xsx += to_i[6]
                xsy += to_i[7]
                heat += to_i[8]
                visc += to_i[9]
                work += to_i[10]
                acc[c, j, 0] += to_j[0]
                acc[c, j, 1] += to_j[1]
                acc[c, j, 2] += to_j[2]
                acc[c, j, 3] += to_j[3]
                acc[c, j, 4] += to_j[4]
                acc[c, j, 5] += to_j[5]
                acc[c, j, 6] += to_j[6]
                acc[c, j, 7] += to_j[7]
                acc[c, j, 8] += to_j[8]
                acc[c, j, 9] += to_j[9]
                acc[c, j, 10] += to_j[10]
                acc[c, j, SUM_MIN_R2] = min(acc[c, j, SUM_MIN_R2], r2)
            acc[c, i, 0], acc[c, i, 1], acc[c, i, 2], acc[c, i, 3] = lxx, lxy, lyx, lyy
            acc[c, i, 4], acc[c, i, 5], acc[c, i, 6], acc[c, i, 7] = ax, ay, xsx, xsy
            acc[c, i, 8], acc[c, i, 9], acc[c, i, 10] = heat, visc, work
            acc[c, i, SUM_MIN_R2] = mind2

    @njit(parallel=True, cache=False, error_model="numpy", boundscheck=False)
    def pair_sums(items, where, s, aux, iv, nstart, nlist, mat, num, acc):
        pc = pair_constants(num)
        for item in prange(items.shape[0]):
            walk_chunk(items[item, 0], items[item, 1], items[item, 2], where, s, aux, iv, nstart,
                       nlist, mat, pc, acc)

    return pair_sums
