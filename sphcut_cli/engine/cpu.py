"""CPU engine: the step schedule (engine.schedule) as numba prange loops over the shared
per-particle physics bodies."""
import time
from functools import lru_cache

import numpy as np
from numba import njit, prange

from ..physics.build import PhysicsOptions, bodies_build, make_physics, make_scalar_physics
from ..physics.layout import (
    M, MAT, MAT_G, MAT_K, MAT_MECHANICAL, MAT_RHO0, PID, RHO, SXX, SXY, SYY, SZZ,
)
from . import neighbours
from .compile_cache import keyed
from .neighbour_lists import NeighbourLists
from .chunks import chunk_table, empty_sums, walk_lists
from .pair_sums import BLOCKS_FROM_PARTICLES, empty_scratch, make_pair_sums, view_width
from .tool_stencil import build_tool_stencil, empty_stencil, uses_tool_stencil
from .schedule import (
    REORDERED, PairSum, Primitive, all_passes, build_loop, finish, gather, rebuild_schedule,
    step_schedule,
)

# No fastmath: its reciprocals and reordering (1.2× on the rates) change the round-off, and with
# it the realisation of the under-resolved chip. Its fused multiply–adds alone (which the CUDA
# engine's compiler makes by default) save 6 % of the pair loop, but the compiler fuses the
# vectorised blocks and the one-pair-at-a-time walk differently, so that a point's numbers
# would depend on the batch it ran in.
OPTS = dict(parallel=True, cache=False, error_model="numpy", boundscheck=False)
# the tool's conduction stencil (engine.tool_stencil), by particle id
STENCIL = ("sbeg", "send", "spartner", "scoef_a", "scoef_b", "snear2")
PAIR_SUM_ARGS = ("items", "where", "s", "aux", "iv", "wbeg", "wend", "wlist", "mat", "num", "acc",
                 "views", "scratch", "scratch_j") + STENCIL
# the CPU's walks of the pairs, each timed as a pass of its own, by their terms
PAIR_LOOPS = {"all": Primitive("pair_loop"), "kinematic": Primitive("pair_loop_kinematic")}


@lru_cache(maxsize=None)
def make_cpu_kernels(options: PhysicsOptions):
    """{pass name: compiled prange loop} for one physics build, plus "derived". A loop whose
    bodies read only some of the build's fields (physics.build.bodies_build) is the one loop of
    every build that agrees on them: compiled, or loaded from the disk cache, once a process."""
    loops = {name: _pass_loop(p, bodies_build(p.bodies, options))
             for name, p in all_passes(options, "cpu").items()}
    loops["derived"] = _derived_loop()
    return loops


@lru_cache(maxsize=None)
def _pass_loop(p, options):
    # the gather, the CPU's reference only, runs serially: the parallel loop's array analysis
    # takes the pair terms' tuples for shapes
    parallel = p not in (gather("all"), gather("kinematic"))
    loop = build_loop(p, "cpu", make_physics(options), {"prange": prange if parallel else range})
    return keyed(njit(**dict(OPTS, parallel=parallel))(loop), f"cpu.{p.name}", options)


@lru_cache(maxsize=None)
def _derived_loop():
    ph = make_scalar_physics()   # float64 output of float64 state, whatever the build
    elastic_energy_density, pressure, von_mises = (ph.elastic_energy_density, ph.pressure,
                                                   ph.von_mises)

    @njit(**OPTS)
    def derived(s, iv, mat, out):
        """out = (p [Pa], von Mises [Pa], elastic energy [J/m]) per particle, for output."""
        for i in prange(s.shape[1]):
            m = iv[MAT, i]
            if mat[m, MAT_MECHANICAL] < 0.5:
                out[0, i] = out[1, i] = out[2, i] = 0.0
                continue
            p = pressure(s[RHO, i], mat[m, MAT_RHO0], mat[m, MAT_K])
            out[0, i] = p
            out[1, i] = von_mises(s[SXX, i], s[SXY, i], s[SYY, i], s[SZZ, i])
            out[2, i] = s[M, i] / s[RHO, i] * elastic_energy_density(
                p, mat[m, MAT_K], s[SXX, i], s[SXY, i], s[SYY, i], s[SZZ, i], mat[m, MAT_G])

    return keyed(derived, "cpu.derived", None)


class CpuEngine:
    """Advances a host State with numba-parallel loops (NUMBA_NUM_THREADS threads). gather=True
    sums the pairs as the CUDA engine does (each from both sides): the reference the CPU's own
    pair sums (engine.pair_sums) are tested against. blocks: the pair sums 32 pairs at a time
    (True), one at a time (False), or by the first batch's size (None: from
    BLOCKS_FROM_PARTICLES, kept when cases leave the batch);
    the same numbers either way."""

    name = "cpu"

    def __init__(self, options: PhysicsOptions, gather=False, blocks=None):
        self.options = options
        self.gather = gather
        self.blocks = blocks
        self.loops = make_cpu_kernels(options)
        self.schedule = step_schedule(options)
        self.rebuild_steps = rebuild_schedule(options)
        self.pass_time = None   # {pass: seconds} when profiling (see profile())

    def prepare(self, state):
        self.lists = NeighbourLists.for_state(state)
        if self.blocks is None:
            # chosen at the first batch and kept when cases leave it: a smaller batch would
            # otherwise compile the other walk mid-run for the same sums
            self.blocks = state.n >= BLOCKS_FROM_PARTICLES
        self.pair_sums = {item.terms: make_pair_sums(self.options, self.blocks, item.terms)
                          for item in self.schedule if isinstance(item, PairSum)}
        n, g = state.n, self.lists.grid
        self.arrays = dict(
            start=np.zeros(g.cells_per_case * g.n_cases + 1, dtype=np.int64),
            cursor=np.zeros(g.cells_per_case * g.n_cases, dtype=np.int64),
            perm=np.zeros(n, dtype=np.int64),
            where=np.zeros(int(state.iv[PID].max()) + 1, dtype=np.int64),
            items=chunk_table(state.iv, state.mat), acc=empty_sums(n),
            views=np.empty(n * view_width(self.options)),
            count=np.zeros(n, dtype=np.int64), nstart=np.zeros(n + 1, dtype=np.int64),
            wbeg=np.zeros(int(state.iv[PID].max()) + 1, dtype=np.int64),
            wend=np.zeros(int(state.iv[PID].max()) + 1, dtype=np.int64),
            nlist=np.zeros(self.lists.initial_capacity(n), dtype=np.int64),
            wlist=np.zeros(self.lists.initial_capacity(n), dtype=np.int64),
            xref=np.zeros((2, n)), grid=g.int_params(), gf=g.float_params())
        a = self.arrays
        a["scratch"], a["scratch_j"] = empty_scratch(a["items"].shape[0])
        # taken at the first list build, from the pair terms of that step's predictor
        self.tool_pairs = uses_tool_stencil(self.options) and not self.gather
        self.stencil_due = self.tool_pairs
        a.update(zip(STENCIL, empty_stencil(a["where"].shape[0])))
        self.spare = {k: np.empty_like(getattr(state, k)) for k in REORDERED}

    def _args(self, state, names, dt, t):
        a = self.arrays
        scalars = dict(dt=dt, t_end=t + dt, r2list=self.lists.r2list)
        return [scalars[k] if k in scalars else a[k] if k in a else getattr(state, k)
                for k in names]

    def _run(self, item, state, dt, t):
        if isinstance(item, PairSum):   # its parts are timed on their own
            if self.gather:
                self._run(gather(item.terms), state, dt, t)
            else:
                self._run(PAIR_LOOPS[item.terms], state, dt, t)
                self._run(finish(item.terms), state, dt, t)
            return
        t0 = time.perf_counter() if self.pass_time is not None else None
        if isinstance(item, Primitive):
            getattr(self, item.name)(state, dt, t)
        else:
            self.loops[item.name](*self._args(state, item.args, dt, t))
        if t0 is not None and item.name != "rebuild":   # its parts are timed on their own
            self._add_time(item.name, t0)

    def _add_time(self, name, t0):
        """Add the time since t0 to pass `name` where profiling (t0 is None otherwise)."""
        if t0 is not None:
            self.pass_time[name] = self.pass_time.get(name, 0.0) + time.perf_counter() - t0

    def pair_loop(self, state, dt, t):
        """Each pair once, into the sums acc (engine.pair_sums); rates_finish_i takes them."""
        self.pair_sums["all"](*self._args(state, PAIR_SUM_ARGS, dt, t))

    def pair_loop_kinematic(self, state, dt, t):
        """The symplectic Euler scheme's second walk: the kinematic terms alone."""
        self.pair_sums["kinematic"](*self._args(state, PAIR_SUM_ARGS, dt, t))

    def step(self, state, dt, t=0.0):
        """One step from t to t + dt of every case in the batch (the midpoint predictor–corrector
        or the symplectic Euler scheme), then the tool contact at t + dt (its forces act in the
        next step)."""
        for item in self.schedule:
            self._run(item, state, dt, t)

    def rates_at(self, state):
        """The rates of the current state (state.d): the step's passes up to the corrector,
        with dt = 0 (the state itself is not advanced)."""
        for item in self.schedule:
            if item.name == "correct":
                break
            self._run(item, state, 0.0, 0.0)

    def rebuild(self, state, dt, t):
        if self.lists.needs_rebuild(lambda: neighbours.max_drift2(state.s, self.arrays["xref"])):
            for item in self.rebuild_steps:
                self._run(item, state, dt, t)
            a = self.arrays
            t0 = time.perf_counter() if self.pass_time is not None else None
            walk_lists(a["items"], a["where"], state.iv, a["nstart"], a["nlist"], a["wbeg"],
                       a["wend"], a["wlist"], self.tool_pairs)
            self._add_time("walk_lists", t0)
            if self.stencil_due:
                a.update(zip(STENCIL, build_tool_stencil(
                    self.options, state.s, state.aux, state.iv, state.mat, state.num,
                    a["nstart"], a["nlist"], a["where"])))
                self.stencil_due = False
            self.lists.rebuilt()

    def sort_by_cell(self, state, dt, t):
        a = self.arrays
        neighbours.assign_cells(state.s, state.iv, a["gf"], a["grid"])
        neighbours.counting_sort(state.iv, a["start"], a["perm"], a["cursor"], a["where"])
        for k, buf in self.spare.items():
            cur = getattr(state, k)
            neighbours.reorder(cur, a["perm"], buf)
            setattr(state, k, buf)
            self.spare[k] = cur

    def neighbour_starts(self, state, dt, t):
        a = self.arrays
        total = neighbours.prefix_sum(a["count"], a["nstart"])
        if total > a["nlist"].shape[0]:
            a["nlist"] = np.zeros(self.lists.grown_capacity(total), dtype=np.int64)
            a["wlist"] = np.zeros_like(a["nlist"])

    def profile(self, on=True):
        """Time each pass of the following steps into self.pass_time {name: s} (or stop)."""
        self.pass_time = {} if on else None

    def host(self, state):
        return state

    def derived(self, state):
        """(p, von Mises, elastic energy) per particle of the current state (output rows only)."""
        out = np.empty((3, state.n))
        self.loops["derived"](state.s, state.iv, state.mat, out)
        return out
