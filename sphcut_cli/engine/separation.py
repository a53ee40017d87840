"""Bodies that come apart while no particle is lost: the tensile instability's other signature.

Elastic bodies (the plate, each ring) must stay whole: each moving particle with a full
neighbourhood at the start is followed through its bonds, the pairs of its neighbours within
BOND_LINK dx then. The deformation gradient of the bonds, F = (Σ dx dXᵀ)(Σ dX dXᵀ)⁻¹, gives the
neighbourhood's equivalent logarithmic strain; an elastic particle's stress carries an
equivalent strain σ_vm/(3G). Their difference is the strain its stress does not carry: near zero
while the body deforms as a solid, and growing where its particles part without resistance (a
crack, or the plate's fan of strands at the clamp face). A distance criterion does not see that
fan: its strands stay linked within 1.5 dx.

A plastic body (the cut's workpiece) flows, and a chip forms from the bonds it breaks; there the
workpiece is counted in pieces, particles linked within PIECE_LINK dx, and a piece split off that
holds more than a stated number of particles is a failure.
"""
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from ..physics.layout import (
    FIXED_VELOCITY, FLAGS, MAT, MAT_G, MAT_MECHANICAL, MAT_PLASTIC, PID, SXX, SXY, SYY, SZZ, X, Y,
)

BOND_LINK = 1.5      # × dx: the nearest and the diagonal neighbours of a lattice
PIECE_LINK = 1.5     # × dx: particles this close belong to one piece


@dataclass(frozen=True)
class Bonds:
    """The bonds of one case's elastic particles, by particle id."""
    ids: np.ndarray        # followed particles (moving, full neighbourhood), sorted
    a: np.ndarray          # per bond: its particle (index into ids) and its neighbour's id
    neighbour: np.ndarray
    dX: np.ndarray         # initial bond vectors [m], (n_bonds, 2)
    B_inv: np.ndarray      # (Σ dX dXᵀ)⁻¹ per followed particle


def elastic_mask(st, sel):
    """Particles of sel whose material is mechanical and elastic."""
    m = st.iv[MAT, sel]
    return (st.mat[m, MAT_MECHANICAL] > 0) & (st.mat[m, MAT_PLASTIC] == 0)


def initial_bonds(st, sel, dx):
    """Bonds of the elastic particles of sel (one case, at the start); None where it has none."""
    body = sel[elastic_mask(st, sel)]
    if len(body) < 3:
        return None
    xy = np.column_stack([st.s[X, body], st.s[Y, body]])
    pairs = cKDTree(xy).query_pairs(BOND_LINK * dx, output_type="ndarray")
    if len(pairs) == 0:
        return None
    a = np.concatenate([pairs[:, 0], pairs[:, 1]])
    b = np.concatenate([pairs[:, 1], pairs[:, 0]])
    count = np.bincount(a, minlength=len(body))
    moving = (st.iv[FLAGS, body] & FIXED_VELOCITY) == 0
    followed = (count >= count.max()) & moving        # a full neighbourhood: not at a surface
    keep = followed[a]
    index = np.cumsum(followed) - 1
    dX = xy[b[keep]] - xy[a[keep]]
    B = np.zeros((followed.sum(), 2, 2))
    np.add.at(B, index[a[keep]], dX[:, :, None] * dX[:, None, :])
    pid = st.iv[PID, body]
    return Bonds(pid[followed], index[a[keep]], pid[b[keep]], dX, np.linalg.inv(B))


def unborne_strain(st, sel, bonds):
    """(ids, strain not carried by the stress) of the bonds' particles still in sel."""
    pid = st.iv[PID, sel]
    order = np.argsort(pid)

    def where(ids):
        return sel[order[np.searchsorted(pid[order], ids)]]
    me, other = where(bonds.ids), where(bonds.neighbour)
    dx = st.s[X, other] - st.s[X, me[bonds.a]]
    dy = st.s[Y, other] - st.s[Y, me[bonds.a]]
    n = len(bonds.ids)
    A = np.empty((n, 2, 2))
    for r, d in enumerate((dx, dy)):
        for c in range(2):
            A[:, r, c] = np.bincount(bonds.a, weights=d * bonds.dX[:, c], minlength=n)
    F = A @ bonds.B_inv
    # the singular values of each F = [[a, b], [c, d]], without cancellation:
    # λ = (√((a + d)² + (c − b)²) ± √((a − d)² + (b + c)²))/2
    a, b, c, d = F[:, 0, 0], F[:, 0, 1], F[:, 1, 0], F[:, 1, 1]
    p, m = np.hypot(a + d, c - b), np.hypot(a - d, b + c)
    log1 = np.log(np.maximum(0.5 * (p + m), 1e-12))                  # plane strain: ln λ3 = 0
    log2 = np.log(np.maximum(0.5 * (p - m), 1e-12))
    mean = (log1 + log2) / 3.0
    kinematic = np.sqrt(2.0 / 3.0 * ((log1 - mean) ** 2 + (log2 - mean) ** 2 + mean ** 2))
    s = st.s
    mises = np.sqrt(1.5 * (s[SXX, me] ** 2 + s[SYY, me] ** 2 + s[SZZ, me] ** 2
                           + 2.0 * s[SXY, me] ** 2))
    carried = mises / (3.0 * st.mat[st.iv[MAT, me], MAT_G])
    return me, kinematic - carried


def pieces(st, sel, dx):
    """Sizes of the pieces of the mechanical particles of sel, linked within PIECE_LINK dx,
    largest first, and each particle's piece label (aligned with the returned indices). A
    particle whose position is not finite belongs to no piece (the health check names it)."""
    m = st.iv[MAT, sel]
    body = sel[st.mat[m, MAT_MECHANICAL] > 0]
    body = body[np.isfinite(st.s[X, body]) & np.isfinite(st.s[Y, body])]
    xy = np.column_stack([st.s[X, body], st.s[Y, body]])
    pairs = cKDTree(xy).query_pairs(PIECE_LINK * dx, output_type="ndarray")
    n = len(body)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    sizes = np.bincount(label)
    rank = np.argsort(-sizes, kind="stable")
    relabel = np.empty_like(rank)
    relabel[rank] = np.arange(len(rank))
    return sizes[rank], body, relabel[label]
