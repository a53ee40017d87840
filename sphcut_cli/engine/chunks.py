"""Each case's particles split into chunks for the CPU's pair loop, and the lists each chunk
walks: the chunks are cut by id where their pair work is equal, each walked by one thread in id
order into its own layer of the sums (engine.pair_sums); a pair is evaluated from the side of its
lower id, so a particle's walk list holds its neighbours of higher id.
"""
import numpy as np
from numba import njit, prange

from ..physics.layout import CASE, FLAGS, MAT, MAT_MECHANICAL, N_SUMS, PID, SUM_MIN_R2, TOOL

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


@njit(inline="always", cache=True)
def first_higher(pid, i, iv, nstart, nlist):
    """The entry of particle i's list (id pid, its list in id order) where its neighbours of
    higher id begin, by bisection."""
    k0, k1 = nstart[i], nstart[i + 1]
    while k0 < k1:
        km = (k0 + k1) // 2
        if iv[PID, nlist[km]] < pid:
            k0 = km + 1
        else:
            k1 = km
    return k0


@njit(inline="always", cache=True)
def walked(i, j, iv, tool_pairs):
    """Whether the walk takes the pair of i and j: not a pair of two tool particles where the
    tool's stencil sums those (engine.tool_stencil)."""
    return not (tool_pairs and (iv[FLAGS, i] & TOOL) and (iv[FLAGS, j] & TOOL))


@njit(parallel=True, cache=True, error_model="numpy", boundscheck=False)
def walk_lists(items, where, iv, nstart, nlist, wbeg, wend, wlist, tool_pairs):
    """The lists as the pair loop walks them, built once per list build: for every chunk
    (chunk_table), in id order, each particle's neighbours of higher id (each pair is evaluated
    from its lower id's side) in wlist[wbeg[id]:wend[id]], less the tool's own pairs where
    tool_pairs (its stencil sums them). The walk then reads its lists in the order it stores
    them, not scattered over memory in the particles' cell order."""
    n_items = items.shape[0]
    size = np.zeros(n_items + 1, dtype=np.int64)
    for item in prange(n_items):
        n = 0
        for pid in range(items[item, 1], items[item, 2]):
            i = where[pid]
            for k in range(first_higher(pid, i, iv, nstart, nlist), nstart[i + 1]):
                n += walked(i, nlist[k], iv, tool_pairs)
        size[item + 1] = n
    for item in range(n_items):
        size[item + 1] += size[item]
    for item in prange(n_items):
        w = size[item]
        for pid in range(items[item, 1], items[item, 2]):
            i = where[pid]
            wbeg[pid] = w
            for k in range(first_higher(pid, i, iv, nstart, nlist), nstart[i + 1]):
                if walked(i, nlist[k], iv, tool_pairs):
                    wlist[w] = nlist[k]
                    w += 1
            wend[pid] = w


def empty_sums(n_id):
    """acc[chunk, particle, sum] as rates_finish_i leaves it: zeros, the smallest r² at 1e30."""
    acc = np.zeros((CHUNKS, n_id, N_SUMS))
    acc[:, :, SUM_MIN_R2] = 1e30
    return acc
