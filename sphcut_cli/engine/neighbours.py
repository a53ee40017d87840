"""The CPU engine's primitives of a neighbour-list rebuild: cell ids keyed by case, a
counting sort (each cell in particle-id order), the reorder, the lists' starts; and the largest drift since the build.

After the sort, the particles of each cell are contiguous and the three cells of a stencil row are
contiguous too, so the list build scans three index ranges per particle (physics.stencil).
"""
from numba import njit, prange

from ..physics.layout import CASE, CELL, PID, X, Y
from ..physics.stencil import drift2_i

OPTS = dict(cache=True, error_model="numpy", boundscheck=False)


@njit(inline="always", cache=True)
def cell_index(x, y, case, xmin, ymin, inv_cs, ncx, ncy, ncase):
    """Cell of a point: clamped into the case's grid, offset by case × cells per case."""
    cx = min(max(int((x - xmin) * inv_cs), 0), ncx - 1)
    cy = min(max(int((y - ymin) * inv_cs), 0), ncy - 1)
    return case * ncase + cy * ncx + cx


@njit(parallel=True, **OPTS)
def assign_cells(s, iv, gf, gi):
    xmin, ymin, inv_cs = gf[0], gf[1], gf[2]
    ncx, ncy, ncase = gi[0], gi[1], gi[2]
    for i in prange(s.shape[1]):
        iv[CELL, i] = cell_index(s[X, i], s[Y, i], iv[CASE, i], xmin, ymin, inv_cs, ncx, ncy,
                                 ncase)


@njit(**OPTS)
def counting_sort(iv, start, perm, cursor, rank):
    """Counting sort of particles by cell, each cell's particles in particle-id order; start has
    n_cells + 1 entries, rank (scratch) more entries than the largest id.

    In id order within a cell, a stencil row's particles come nearly in the order the lists
    keep (by id), so the insertion that orders each list moves few entries."""
    start[:] = 0
    n = iv.shape[1]
    for i in range(n):
        start[iv[CELL, i] + 1] += 1
    for c in range(start.shape[0] - 1):
        start[c + 1] += start[c]
    cursor[:] = start[:-1]
    rank[:] = -1
    for i in range(n):
        rank[iv[PID, i]] = i
    for p in range(rank.shape[0]):
        i = rank[p]
        if i >= 0:
            c = iv[CELL, i]
            perm[cursor[c]] = i
            cursor[c] += 1


@njit(parallel=True, **OPTS)
def reorder(src, perm, dst):
    """dst[:, k] = src[:, perm[k]] for every field."""
    nf = src.shape[0]
    for k in prange(perm.shape[0]):
        p = perm[k]
        for f in range(nf):
            dst[f, k] = src[f, p]


@njit(**OPTS)
def prefix_sum(count, nstart):
    """nstart[i] = Σ_{k<i} count[k] (n + 1 entries); returns the total."""
    nstart[0] = 0
    for i in range(count.shape[0]):
        nstart[i + 1] = nstart[i] + count[i]
    return nstart[count.shape[0]]


@njit(**OPTS)
def max_drift2(s, xref):
    """The largest squared distance a particle has moved since the lists were built [m²]."""
    m = 0.0
    for i in range(s.shape[1]):
        m = max(m, drift2_i(i, s, xref))
    return m
