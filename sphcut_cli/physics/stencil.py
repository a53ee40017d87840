"""The neighbours of the gather loops (rates_i, moments_i): a list per particle, built from the
cell stencil at the support 2h plus a skin and kept while no particle has moved more than half
the skin since (Verlet 1967), so every pair closer than 2h at any step in between is on it.

After the engine's cell sort, the particles of each cell are contiguous and the three cells of a
stencil row are contiguous too, so each row is one index range.
"""
from numba import njit

from .layout import CELL, PID, X, Y


@njit(inline="always", cache=True)
def stencil_row(c, ddy, grid, start):
    """method.md §1: the candidates j of an SPH sum in row ddy ∈ {−1, 0, 1} around cell c [-].

    grid = (ncx, ncy, cells per case); start: cell starts. Returns (jb, je); empty beyond the
    case's grid (cells are keyed by case, so no range crosses into another case).
    """
    ncx, ncy, ncase = grid[0], grid[1], grid[2]
    local = c % ncase
    cy = local // ncx
    cx = local - cy * ncx
    yy = cy + ddy
    if yy < 0 or yy >= ncy:
        return 0, 0
    row = c - local + yy * ncx
    return start[row + max(cx - 1, 0)], start[row + min(cx + 1, ncx - 1) + 1]


@njit(inline="always", cache=True)
def listed(s, i, j, r2list):
    """method.md §1: whether j ≠ i lies closer to i than the list radius √r2list [-]."""
    dx = s[X, i] - s[X, j]
    dy = s[Y, i] - s[Y, j]
    return dx * dx + dy * dy < r2list and j != i


@njit(inline="always", cache=True)
def count_neighbours_i(i, s, iv, start, grid, r2list, count):
    """method.md §1: count[i] = the number of j ≠ i closer than the list radius √r2list [-]."""
    c = iv[CELL, i]
    n = 0
    for ddy in range(-1, 2):
        jb, je = stencil_row(c, ddy, grid, start)
        for j in range(jb, je):
            n += listed(s, i, j, r2list)
    count[i] = n


@njit(inline="always", cache=True)
def fill_neighbours_i(i, s, iv, start, grid, r2list, nstart, nlist):
    """method.md §1: nlist[nstart[i]:nstart[i + 1]] = those j, ordered by particle id [-].

    In id order, every sum over the list adds the same terms in the same order whenever the
    list was built and wherever the particles lie in memory: a run's numbers do not depend on
    when it was resumed or with which cases it was batched.
    """
    c = iv[CELL, i]
    k0 = nstart[i]
    k = k0
    for ddy in range(-1, 2):
        jb, je = stencil_row(c, ddy, grid, start)
        for j in range(jb, je):
            if listed(s, i, j, r2list):
                # insertion by id: a list holds a few tens of entries
                pid = iv[PID, j]
                a = k
                while a > k0 and iv[PID, nlist[a - 1]] > pid:
                    nlist[a] = nlist[a - 1]
                    a -= 1
                nlist[a] = j
                k += 1


@njit(inline="always", cache=True)
def mark_reference_i(i, s, xref):
    """method.md §1: xref[:, i] = the position of particle i when the list was built [m]."""
    xref[0, i] = s[X, i]
    xref[1, i] = s[Y, i]


@njit(inline="always", cache=True)
def drift2_i(i, s, xref):
    """method.md §1: the squared distance particle i has moved since the list was built [m²]."""
    ex = s[X, i] - xref[0, i]
    ey = s[Y, i] - xref[1, i]
    return ex * ex + ey * ey


@njit(inline="always", cache=True)
def index_by_id_i(i, iv, where):
    """method.md §1: where[id] = the current index of the particle with that id, for the
    ghosts to find their mirror and the CPU's pair loop to walk a case in id order [-]."""
    where[iv[PID, i]] = i
