"""The plate's first period as its discrete linear operator gives it: a modal analysis, in NumPy,
of the corrected SPH plate at rest (K = Σ_i V_i B_iᵀ D B_i from the velocity gradient of the
naive oracle's corrected gradient, lumped masses, the clamp held at rest or by odd images of
the plate, a constraint u_image = −u_partner written into K). No artificial
terms and no large deflection: the period the scheme would have if it had no tensile instability."""
import math

import numpy as np
import scipy.sparse as sparse
import scipy.sparse.linalg as splinalg
from scipy.spatial import cKDTree

from sphcut_cli.scenes.common import square_lattice
from tests.naive import correction, kernel
from tests.validation.plate_fem import plane_strain_elasticity


def modal_period(length, thickness, clamp, per_thickness, h_over_dx, E, nu, rho,
                 face_images=False):
    """First period [s] of the discrete plate; plane strain, S_zz kept (λ of 3D).

    face_images: the held particles within 2h of the face move as −u of their mirror images
    and, like the rest of the clamp, carry no strain energy (K = Pᵀ K_plate P); else they are
    at rest and the whole lattice's strain energy counts."""
    dx = thickness / per_thickness
    h = h_over_dx * dx
    x, y = square_lattice(-clamp, length, -0.5 * thickness, 0.5 * thickness, dx)   # the scene's
    n = x.size
    V = np.full(n, dx * dx)
    D = plane_strain_elasticity(E, nu)
    tree = cKDTree(np.c_[x, y])
    rows, cols, vals = [], [], []
    for i in range(n):
        if face_images and x[i] < 0:
            continue
        js = np.array([j for j in tree.query_ball_point((x[i], y[i]), 2 * h * (1 - 1e-12))
                       if j != i])
        dxm, dym = (x[i] - x[js])[None, :], (y[i] - y[js])[None, :]
        w = kernel(np.hypot(dxm, dym), h)[0]
        C, p = correction(V[js], dxm, dym, w, h, np.ones_like(w, dtype=bool))
        g = np.einsum("ak,jk->ja", C[0], p[0]) * (w[0] / h)[:, None]   # ĝ_ij
        dofs = np.r_[2 * js, 2 * js + 1, 2 * i, 2 * i + 1]
        B = np.zeros((3, dofs.size))   # (ε_xx, ε_yy, γ_xy) of particle i from the displacements
        k = js.size
        B[0, :k], B[1, k:2 * k] = V[js] * g[:, 0], V[js] * g[:, 1]
        B[2, :k], B[2, k:2 * k] = V[js] * g[:, 1], V[js] * g[:, 0]
        B[0, 2 * k], B[1, 2 * k + 1] = -B[0, :k].sum(), -B[1, k:2 * k].sum()
        B[2, 2 * k], B[2, 2 * k + 1] = -B[2, :k].sum(), -B[2, k:2 * k].sum()
        Ki = V[i] * B.T @ D @ B
        rows.append(np.repeat(dofs, dofs.size))
        cols.append(np.tile(dofs, dofs.size))
        vals.append(Ki.ravel())
    K = sparse.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(2 * n, 2 * n)).tocsc()
    free = x > 0
    if face_images:
        image = np.flatnonzero((x < 0) & (x > -2 * h))
        partner = tree.query(np.c_[-x[image], y[image]])[1]
        column = np.cumsum(free) - 1   # a free particle's place among the free ones
        rows = np.r_[np.flatnonzero(free), image]
        cols = np.r_[column[free], column[partner]]
        signs = np.r_[np.ones(free.sum()), -np.ones(image.size)]
        P = sparse.coo_matrix((np.r_[signs, signs], (np.r_[2 * rows, 2 * rows + 1],
                                                     np.r_[2 * cols, 2 * cols + 1])),
                              shape=(2 * n, 2 * int(free.sum()))).tocsr()
        K = (P.T @ K @ P).tocsc()
    else:
        K = K[np.repeat(free, 2)][:, np.repeat(free, 2)]
    mass = sparse.identity(K.shape[0]) * rho * dx * dx
    omega2 = splinalg.eigsh(K, k=1, M=mass, sigma=0, which="LM")[0]
    return 2 * math.pi / math.sqrt(omega2[0])


def richardson(coarse, medium, fine):
    """(limit, order) from three values at a refinement ratio of 2 each."""
    ratio = (coarse - medium) / (medium - fine)
    return fine - (medium - fine) / (ratio - 1), math.log2(ratio)


if __name__ == "__main__":
    # the convergence figures of docs/validation.md: `python -m tests.validation.plate_modes` (~2 minutes)
    from tests.validation.test_gray_2001_plate import (
        T_THEORY, continuum_period, plate_modal_period)
    periods = [plate_modal_period(n) for n in (10, 20, 40)]
    for n, T in zip((10, 20, 40), periods):
        print(f"H/dx = {n:2d}: {T:.5f} s, {100 * (T / T_THEORY - 1):+.2f} % on {T_THEORY} s")
    limit, order = richardson(*periods)
    print(f"limit {limit:.5f} s ({100 * (limit / T_THEORY - 1):+.2f} %), order {order:.2f}")
    continuum = continuum_period(across=16)
    print(f"finite elements {continuum:.5f} s; the modal periods on it: "
          + ", ".join(f"{100 * (T / continuum - 1):+.2f} %" for T in periods))
