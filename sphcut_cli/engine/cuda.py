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
from ..physics.layout import PID
from .neighbour_lists import NeighbourLists
from .schedule import REORDERED, PairSum, Primitive, gather, rebuild_schedule, step_schedule

BLOCK = 128
COPIED = ("s", "s0", "d", "aux", "cont", "iv", "mat", "num", "tool", "friction")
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
    """Advances a batch State on the GPU: the step schedule (engine.schedule), one kernel a pass."""

    name = "cuda"

    def __init__(self, options: PhysicsOptions):
        if not gpu_available():
            raise Unavailable("numerics.engine = \"cuda\": numba-cuda finds no CUDA GPU on this "
                              "machine; use engine = \"auto\" or \"cpu\"")
        from numba import config

        from .cuda_kernels import compile_kernels
        self.options = options
        # the simulator runs a block as Python threads: keep its one-block scan small
        self.scan_threads = 32 if config.ENABLE_CUDASIM else 512
        self.k = compile_kernels(options, self.scan_threads)
        self.schedule = step_schedule(options)
        self.rebuild_steps = rebuild_schedule(options)

    def prepare(self, state):
        with device_errors("allocating the state", state.n):
            self._allocate(state)

    def _allocate(self, state):
        from numba import cuda
        self.lists = NeighbourLists.for_state(state)
        g = self.lists.grid
        n, n_cells = state.n, g.cells_per_case * g.n_cases
        self.dev = {k: cuda.to_device(np.ascontiguousarray(getattr(state, k))) for k in COPIED}
        self.spare = {k: cuda.device_array_like(self.dev[k]) for k in REORDERED}
        self.dev.update(
            grid=cuda.to_device(g.int_params()), gf=cuda.to_device(g.float_params()),
            cell_count=cuda.to_device(np.zeros(n_cells, dtype=np.int64)),
            start=cuda.device_array(n_cells + 1, dtype=np.int64),
            cell_cursor=cuda.device_array(n_cells, dtype=np.int64),
            perm=cuda.device_array(n, dtype=np.int64),
            where=cuda.device_array(int(state.iv[PID].max()) + 1, dtype=np.int64),
            count=cuda.to_device(np.zeros(n, dtype=np.int64)),
            cursor=cuda.device_array(n, dtype=np.int64),
            nstart=cuda.device_array(n + 1, dtype=np.int64),
            nlist=cuda.device_array(self.lists.initial_capacity(n), dtype=np.int64),
            xref=cuda.device_array((2, n), dtype=np.float64),
            drift=cuda.device_array(1, dtype=np.float64))
        self.blocks = (n + BLOCK - 1) // BLOCK
        self.cell_blocks = (n_cells + BLOCK - 1) // BLOCK
        self.no_drift = np.zeros(1)

    def step(self, state, dt, t=0.0):
        """One step of every case (the case's integrator), then the contact at t + dt (as the
        CPU)."""
        with device_errors(f"a step at t = {t:.6g} s", state.n):
            for item in self.schedule:
                self._run(item, dt, t)

    def _run(self, item, dt, t):
        if isinstance(item, PairSum):   # a thread per particle over its whole list
            item = gather(item.terms)
        if isinstance(item, Primitive):
            getattr(self, item.name)(dt, t)
            return
        D = self.dev
        scalars = dict(dt=float(dt), t_end=float(t + dt), r2list=float(self.lists.r2list))
        args = [scalars[a] if a in scalars else D[a] for a in item.args]
        getattr(self.k, item.name)[self.blocks, BLOCK](*args)

    def _max_drift2(self):
        """The largest squared drift on the device; one value back to the host a step (the
        rebuild is decided there, since it may grow the lists)."""
        D = self.dev
        D["drift"].copy_to_device(self.no_drift)
        self.k.max_drift[self.blocks, BLOCK](D["s"], D["xref"], D["drift"])
        return float(D["drift"].copy_to_host()[0])

    def rebuild(self, dt, t):
        if self.lists.needs_rebuild(self._max_drift2):
            for item in self.rebuild_steps:
                self._run(item, dt, t)
            self.lists.rebuilt()

    def sort_by_cell(self, dt, t):
        k, D, S, nb, b = self.k, self.dev, self.spare, self.blocks, BLOCK
        k.cells[nb, b](D["s"], D["iv"], D["gf"], D["grid"], D["cell_count"])
        k.scan[1, self.scan_threads](D["cell_count"], D["start"], D["cell_cursor"])
        k.place[nb, b](D["iv"], D["cell_cursor"], D["perm"])
        k.order[self.cell_blocks, b](D["start"], D["perm"], D["iv"])
        for name in REORDERED:
            k.reorder[nb, b](D[name], D["perm"], S[name])
            D[name], S[name] = S[name], D[name]

    def neighbour_starts(self, dt, t):
        from numba import cuda
        D = self.dev
        self.k.scan[1, self.scan_threads](D["count"], D["nstart"], D["cursor"])
        n = D["nstart"].shape[0] - 1
        total = int(D["nstart"][n:].copy_to_host()[0])
        if total > D["nlist"].shape[0]:
            D["nlist"] = cuda.device_array(self.lists.grown_capacity(total), dtype=np.int64)

    def host(self, state):
        """Copy the device state into the host State (output rows only) and return it."""
        with device_errors("copying the state back", state.n):
            for name in RETURNED:
                self.dev[name].copy_to_host(getattr(state, name))
        return state

    def derived(self, state):
        """(p, von Mises, elastic energy) per particle, from the host copy of the last row."""
        from .cpu import make_cpu_kernels
        out = np.empty((3, state.n))
        make_cpu_kernels(self.options)["derived"](state.s, state.iv, state.mat, out)
        return out

    def synchronize(self):
        from numba import cuda
        cuda.synchronize()
