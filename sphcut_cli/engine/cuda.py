"""CUDA engine: the whole batch on one GPU, state on the device for the whole run.

Neighbour search, tool motion (from t, inside contact_i) and the force sums (per-particle running
impulses, reduced on the host at output rows only) all stay on the device; the host copies the
state back only when the stepper asks for an output row. Importing this module needs numba-cuda,
not a GPU; building a CudaEngine needs a GPU (or the simulator).
"""
import numpy as np

from contextlib import contextmanager

from ..errors import DeviceFailure, Unavailable
from ..physics.build import PhysicsOptions

BLOCK = 128
COPIED = ("s", "s0", "d", "aux", "cont", "iv", "mat", "num", "tool", "cases")
REORDERED = ("s", "d", "cont", "iv")
RETURNED = ("s", "d", "aux", "cont", "iv")   # read by observe and the health checks; d for checkpoints


def gpu_available():
    """True when numba-cuda sees a usable GPU (or runs its simulator); never raises."""
    try:
        from numba import cuda
        return bool(cuda.is_available())
    except Exception:   # a broken driver is "no GPU" for engine = "auto"
        return False


@contextmanager
def device_errors(what, n_particles):
    """A CUDA driver error (out of memory, a failed launch) as one DeviceFailure line."""
    try:
        from numba.cuda.cudadrv.error import CudaDriverError
    except ImportError:   # the simulator has no driver, and no driver errors
        CudaDriverError = ()
    try:
        yield
    except CudaDriverError as e:
        raise DeviceFailure(f"CUDA engine: {what} failed for a batch of {n_particles} "
                            f"particles: {e}; the batch's points are left to resume (run the "
                            f"sweep again, with --batch smaller)") from None


class CudaEngine:
    """Advances a batch State on the GPU with the kernels of cuda_kernels."""

    name = "cuda"

    def __init__(self, options: PhysicsOptions):
        if not gpu_available():
            raise Unavailable("numerics.engine = \"cuda\": numba-cuda finds no CUDA GPU on this "
                              "machine; use engine = \"auto\" or \"cpu\"")
        from numba import config

        from .cpu import make_cpu_kernels
        from .cuda_kernels import compile_kernels
        self.options = options
        # the simulator runs a block as Python threads: keep its one-block scan small
        self.scan_threads = 32 if config.ENABLE_CUDASIM else 512
        self.k = compile_kernels(options, self.scan_threads)
        self._derived = make_cpu_kernels(options)[-1]

    def prepare(self, state):
        with device_errors("allocating the state", state.n):
            self._allocate(state)

    def _allocate(self, state):
        from numba import cuda
        g = state.grid
        n_cells = g.cells_per_case * g.n_cases
        self.dev = {k: cuda.to_device(np.ascontiguousarray(getattr(state, k))) for k in COPIED}
        self.spare = {k: cuda.device_array_like(self.dev[k]) for k in REORDERED}
        self.gi = cuda.to_device(g.int_params())
        self.gf = cuda.to_device(g.float_params())
        self.count = cuda.to_device(np.zeros(n_cells, dtype=np.int64))
        self.start = cuda.device_array(n_cells + 1, dtype=np.int64)
        self.cursor = cuda.device_array(n_cells, dtype=np.int64)
        self.perm = cuda.device_array(state.n, dtype=np.int64)
        self.where = cuda.device_array(state.n, dtype=np.int64)
        self.blocks = (state.n + BLOCK - 1) // BLOCK
        self.cell_blocks = (n_cells + BLOCK - 1) // BLOCK

    def step(self, state, dt, t=0.0):
        """One predictor–corrector step of every case, then the contact at t + dt (as the CPU)."""
        with device_errors(f"a step at t = {t:.6g} s", state.n):
            self._step(state, dt, t)

    def _step(self, state, dt, t):
        k, D, S = self.k, self.dev, self.spare
        nb, b = self.blocks, BLOCK
        k.cells[nb, b](D["s"], D["iv"], self.gf, self.gi, self.count)
        k.scan[1, self.scan_threads](self.count, self.start, self.cursor)
        k.place[nb, b](D["iv"], self.cursor, self.perm)
        k.order[self.cell_blocks, b](self.start, self.perm)
        k.reorder_predict[nb, b](D["s"], D["d"], D["cont"], D["iv"], self.perm, S["s"], S["d"],
                                 S["cont"], S["iv"], D["s0"], D["aux"], D["mat"], D["num"],
                                 float(dt))
        for name in REORDERED:
            D[name], S[name] = S[name], D[name]
        if self.options.gradient_correction:
            k.moments[nb, b](D["s"], D["aux"], D["iv"], self.start, self.gi, D["mat"], D["num"])
        if self.options.mirror_ghosts or self.options.image_ghosts:
            k.index_by_id[nb, b](D["iv"], self.where)
        if self.options.mirror_ghosts:
            k.ghosts[nb, b](D["s"], D["aux"], D["iv"], self.where)
        if self.options.image_ghosts:
            k.image_velocities[nb, b](D["s"], D["iv"], self.where)
        k.rates[nb, b](D["s"], D["aux"], D["cont"], D["iv"], self.start, self.gi, D["mat"],
                       D["num"], D["d"])
        if self.options.image_ghosts:
            k.image_reactions[nb, b](D["s"], D["d"], D["aux"], D["iv"], self.where)
        k.correct_contact[nb, b](D["s"], D["s0"], D["d"], D["cont"], D["iv"], D["mat"], D["num"],
                                 D["tool"], D["cases"], float(t + dt), float(dt))

    def host(self, state):
        """Copy the device state into the host State (output rows only) and return it."""
        with device_errors("copying the state back", state.n):
            for name in RETURNED:
                self.dev[name].copy_to_host(getattr(state, name))
        return state

    def derived(self, state):
        """(p, von Mises, elastic energy) per particle, from the host copy of the last row."""
        out = np.empty((3, state.n))
        self._derived(state.s, state.iv, state.mat, out)
        return out

    def synchronize(self):
        from numba import cuda
        cuda.synchronize()
