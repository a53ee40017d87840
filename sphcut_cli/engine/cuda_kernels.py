"""The CUDA kernels as plain Python functions: one kernel per pass of the step schedule
(engine.schedule) over the same per-particle physics bodies the CPU engine runs (numba-cuda
compiles each @njit body into a device function), and the engine's own primitives.

Kept apart from the engine so that the kernels can be type-checked and compiled to PTX on a
machine without a GPU (tests/engine/test_cuda.py). Nothing here touches a device.

A step is three launches (predict, rates, correct with the contact) and one for the drift, more
where the scene has a gradient correction or ghosts. A rebuild sorts by cell in four (cell ids
with a histogram, a one-block scan, placement, a per-cell insertion sort, so that the order
inside a cell is the CPU's, by particle id, run to run), reorders, counts the neighbours,
scans the counts (the same one-block scan) and fills the lists.
"""
from types import SimpleNamespace

from numba import cuda, from_dtype, types

from ..physics.build import PhysicsOptions, make_physics
from ..physics.layout import CASE, CELL, PID, X, Y
from ..physics.records import FRICTION, NUMERICS, TOOL
from ..physics.stencil import drift2_i
from .neighbours import cell_index
from .schedule import ARG_KINDS, all_passes, build_loop

F2 = types.float64[:, ::1]
F1 = types.float64[::1]
I2 = types.int64[:, ::1]
I1 = types.int64[::1]
F = types.float64


def kernel_functions(options: PhysicsOptions, scan_threads: int):
    """{name: plain Python kernel function} for one physics build; scan_threads is the block size
    of the scan kernel (a compile-time constant of its shared array)."""
    ph = make_physics(options)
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

    def order(start, perm, iv):
        """Atomic placement leaves a cell's particles in any order: sort each cell's slice by
        particle id, which is exactly the CPU's counting sort."""
        c = cuda.grid(1)
        if c < start.shape[0] - 1:
            a0 = start[c]
            for a in range(a0 + 1, start[c + 1]):
                v = perm[a]
                key = iv[PID, v]
                b = a - 1
                while b >= a0 and iv[PID, perm[b]] > key:
                    perm[b + 1] = perm[b]
                    b -= 1
                perm[b + 1] = v

    def reorder(src, perm, dst):
        """dst[:, k] = src[:, perm[k]] for every field (float or integer columns)."""
        k = cuda.grid(1)
        if k < perm.shape[0]:
            p = perm[k]
            for f in range(src.shape[0]):
                dst[f, k] = src[f, p]

    def max_drift(s, xref, out):
        """out[0] = the largest squared drift since the lists were built (out zeroed before)."""
        i = cuda.grid(1)
        if i < s.shape[1]:
            cuda.atomic.max(out, 0, drift2_i(i, s, xref))

    kernels = dict(cells=cells, scan=scan, place=place, order=order, reorder=reorder,
                   max_drift=max_drift)
    for name, p in all_passes(options, "cuda").items():
        kernels[name] = build_loop(p, "cuda", ph, {"cuda": cuda})
    return kernels


_TYPES = dict(f2=F2, i2=I2, f1=F1, i1=I1, f=F, numerics=from_dtype(NUMERICS)[::1],
              tool=from_dtype(TOOL)[::1], friction=from_dtype(FRICTION)[::1])


def signatures(options: PhysicsOptions):
    """{kernel name: argument types} of every kernel of one build, for offline compilation (the
    engine compiles lazily, on each kernel's first launch)."""
    sig = dict(cells=(F2, I2, F1, I1, I1), scan=(I1, I1, I1), place=(I2, I1, I1),
               order=(I1, I1, I2), reorder=(F2, I1, F2), max_drift=(F2, F2, F1))
    for name, p in all_passes(options, "cuda").items():
        sig[name] = tuple(_TYPES[ARG_KINDS[a]] for a in p.args)
    return sig


def compile_kernels(options: PhysicsOptions, scan_threads: int):
    """The kernels for the current device, each compiled on its first launch."""
    fns = kernel_functions(options, scan_threads)
    return SimpleNamespace(**{name: cuda.jit(fn) for name, fn in fns.items()})
