"""The CUDA kernels as plain Python functions: thin launchers over the same per-particle physics
bodies the CPU engine runs (numba-cuda compiles each @njit body into a device function).

Kept apart from the engine so that the kernels can be type-checked and compiled to PTX on a
machine without a GPU (tests/engine/test_cuda.py). Nothing here touches a device.

One step is seven launches: cell ids with a histogram, a one-block scan, placement, a per-cell
insertion sort (so the order inside a cell is the CPU's stable counting sort, run to run), then
reorder + predictor, rates, corrector + contact; before the rates, moments where the
kernel-gradient correction is on, index_by_id + ghosts where the scene has thermal mirror
ghosts, index_by_id + image_velocities (and image_reactions after the rates) where it has a
clamp held by images.
"""
from types import SimpleNamespace

from numba import cuda, types

from ..physics.build import PhysicsOptions, make_physics
from ..physics.layout import CASE, CELL, PID, X, Y
from .neighbours import cell_index

F2 = types.float64[:, ::1]
F1 = types.float64[::1]
I2 = types.int64[:, ::1]
I1 = types.int64[::1]
F = types.float64


def kernel_functions(options: PhysicsOptions, scan_threads: int):
    """{name: plain Python kernel function} for one physics build; scan_threads is the block size
    of the scan kernel (a compile-time constant of its shared array)."""
    ph = make_physics(options)
    predict_i, rates_i, correct_i, contact_i = ph.predict_i, ph.rates_i, ph.correct_i, ph.contact_i
    moments_i, ghost_i = ph.moments_i, ph.ghost_i
    image_velocity_i, image_reaction_i = ph.image_velocity_i, ph.image_reaction_i
    CONTACT = options.contact
    NT = scan_threads

    def cells(s, iv, gf, gi, count):
        i = cuda.grid(1)
        if i < s.shape[1]:
            c = cell_index(s[X, i], s[Y, i], iv[CASE, i], gf[0], gf[1], gf[2], gi[0], gi[1], gi[2])
            iv[CELL, i] = c
            cuda.atomic.add(count, c, 1)

    def scan(count, start, cursor):
        """Exclusive prefix sum of count into start (n_cells + 1) and cursor; zeroes count.
        One block: each thread sums a contiguous chunk, thread 0 scans the chunk sums."""
        partial = cuda.shared.array(NT, types.int64)
        t = cuda.threadIdx.x
        n = count.shape[0]
        chunk = (n + NT - 1) // NT
        a = min(t * chunk, n)
        b = min(a + chunk, n)
        acc = 0
        for c in range(a, b):
            acc += count[c]
        partial[t] = acc
        cuda.syncthreads()
        if t == 0:
            run = 0
            for k in range(NT):
                v = partial[k]
                partial[k] = run
                run += v
            start[n] = run
        cuda.syncthreads()
        run = partial[t]
        for c in range(a, b):
            start[c] = run
            cursor[c] = run
            run += count[c]
            count[c] = 0

    def place(iv, cursor, perm):
        i = cuda.grid(1)
        if i < iv.shape[1]:
            perm[cuda.atomic.add(cursor, iv[CELL, i], 1)] = i

    def order(start, perm):
        """Atomic placement leaves a cell's particles in any order: sort each cell's slice by
        particle index, which is exactly the CPU's stable counting sort."""
        c = cuda.grid(1)
        if c < start.shape[0] - 1:
            a0 = start[c]
            for a in range(a0 + 1, start[c + 1]):
                v = perm[a]
                b = a - 1
                while b >= a0 and perm[b] > v:
                    perm[b + 1] = perm[b]
                    b -= 1
                perm[b + 1] = v

    def reorder_predict(s, d, cont, iv, perm, s_new, d_new, cont_new, iv_new, s0, aux, mat, num,
                        dt):
        k = cuda.grid(1)
        if k < perm.shape[0]:
            p = perm[k]
            for f in range(s.shape[0]):
                s_new[f, k] = s[f, p]
            for f in range(d.shape[0]):
                d_new[f, k] = d[f, p]
            for f in range(cont.shape[0]):
                cont_new[f, k] = cont[f, p]
            for f in range(iv.shape[0]):
                iv_new[f, k] = iv[f, p]
            predict_i(k, s_new, s0, d_new, aux, iv_new, mat, num, dt)

    def moments(s, aux, iv, start, grid, mat, num):
        i = cuda.grid(1)
        if i < s.shape[1]:
            moments_i(i, s, aux, iv, start, grid, mat, num)

    def index_by_id(iv, where):
        k = cuda.grid(1)
        if k < iv.shape[1]:
            where[iv[PID, k]] = k

    def ghosts(s, aux, iv, where):
        i = cuda.grid(1)
        if i < s.shape[1]:
            ghost_i(i, s, aux, iv, where)

    def image_velocities(s, iv, where):
        i = cuda.grid(1)
        if i < s.shape[1]:
            image_velocity_i(i, s, iv, where)

    def image_reactions(s, d, aux, iv, where):
        i = cuda.grid(1)
        if i < s.shape[1]:
            image_reaction_i(i, s, d, aux, iv, where)

    def rates(s, aux, cont, iv, start, grid, mat, num, d):
        i = cuda.grid(1)
        if i < s.shape[1]:
            rates_i(i, s, aux, cont, iv, start, grid, mat, num, d)

    def correct_contact(s, s0, d, cont, iv, mat, num, tool, cases, t, dt):
        i = cuda.grid(1)
        if i < s.shape[1]:
            correct_i(i, s, s0, d, iv, mat, num, dt)
            if CONTACT:
                contact_i(i, s, cont, iv, mat, tool, cases, t, dt)

    return dict(cells=cells, scan=scan, place=place, order=order,
                reorder_predict=reorder_predict, moments=moments, index_by_id=index_by_id,
                ghosts=ghosts, image_velocities=image_velocities,
                image_reactions=image_reactions, rates=rates, correct_contact=correct_contact)


SIGNATURES = dict(
    cells=(F2, I2, F1, I1, I1),
    scan=(I1, I1, I1),
    place=(I2, I1, I1),
    order=(I1, I1),
    reorder_predict=(F2, F2, F2, I2, I1, F2, F2, F2, I2, F2, F2, F2, F1, F),
    moments=(F2, F2, I2, I1, I1, F2, F1),
    index_by_id=(I2, I1),
    ghosts=(F2, F2, I2, I1),
    image_velocities=(F2, I2, I1),
    image_reactions=(F2, F2, F2, I2, I1),
    rates=(F2, F2, F2, I2, I1, I1, F2, F1, F2),
    correct_contact=(F2, F2, F2, F2, I2, F2, F1, F1, F2, F, F),
)


def compile_kernels(options: PhysicsOptions, scan_threads: int):
    """The kernels compiled for the current device with fixed signatures (no per-launch typing)."""
    fns = kernel_functions(options, scan_threads)
    return SimpleNamespace(**{name: cuda.jit((types.void(*SIGNATURES[name])))(fn)
                              for name, fn in fns.items()})
