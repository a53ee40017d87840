"""Run by test_cuda.py in a fresh process with NUMBA_ENABLE_CUDASIM=1 and
NUMBA_DISABLE_JIT=1 (the simulator cannot pass its arrays to compiled @njit bodies): the CUDA
engine's launches and the CPU engine advance copies of one tiny two-case cut in contact with the
tool; prints the largest relative difference of every array, in particle-id order, as JSON."""
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from numba import config  # noqa: E402

from sphcut_cli.bench.agreement import advance_copies, relative_differences  # noqa: E402
from sphcut_cli.case.load import load_case  # noqa: E402
from sphcut_cli.physics.layout import EPS, FLAGS, RESTING  # noqa: E402
from sphcut_cli.scenes import build_scene  # noqa: E402

# 16 × 7 lattice nodes a case, 224 particles in the batch
TINY = ["workpiece.length_mm=0.25", "workpiece.height_mm=0.1", "workpiece.particles_over_height=7",
        "cut.depth_mm=0.07", "cut.length_mm=0.04"]


def main(case_file, n_steps, *overrides):
    assert config.ENABLE_CUDASIM and config.DISABLE_JIT
    case = load_case(case_file, TINY + list(overrides))
    scene = build_scene(case, [(0.5, 2.0), (1.2, 4.0)])
    state = scene.state()
    state.tool[0]["tip_x0"] += 3.0 * scene.dx   # two lattice columns inside the tool from step 1
    states = advance_copies(state, scene.options, scene.dt, n_steps, ("cpu", "cuda"))
    report = {"n_particles": int(state.n), "n_cases": int(state.grid.n_cases),
              "in_contact": int((np.abs(states["cpu"].cont[0]) > 0).sum()),
              "plastic": int((states["cpu"].s[EPS] > 0).sum()),
              "resting": int(((states["cpu"].iv[FLAGS] & RESTING) != 0).sum()),
              "return_norm": scene.options.return_norm,
              "integrator": scene.options.integrator,
              "contact": [scene.options.contact_method, scene.options.contact_slip]}
    report.update(relative_differences(states["cpu"], states["cuda"]))
    print(json.dumps(report))




def _validation_check(name, overrides, n_steps, report):
    """A validation scene advanced by both engines; report(state, scene) → its own entries."""
    assert config.ENABLE_CUDASIM and config.DISABLE_JIT
    root = Path(__file__).resolve().parents[2]
    scene = build_scene(load_case(root / "cases" / "validation" / f"{name}.toml", overrides), None)
    state = scene.state()
    states = advance_copies(state, scene.options, scene.dt, n_steps, ("cpu", "cuda"))
    out = {"n_particles": int(state.n), **report(state, scene)}
    out.update(relative_differences(states["cpu"], states["cuda"]))
    print(json.dumps(out))


def heat_check(n_steps):
    """The stepped face with its mirror ghosts (odd behind the face, even beyond the sides)."""
    from sphcut_cli.physics.layout import MIRROR
    _validation_check("heat_step", ["heat.length_m=0.1e-3", "heat.width_m=0.04e-3"], n_steps,
                      lambda st, sc: {"n_ghosts": int((st.iv[MIRROR] >= 0).sum())})


def plate_check(n_steps, *overrides):
    """The plate with its quadratic gradient correction (the moments kernel and the corrected
    momentum equation), shortened to a few columns."""
    _validation_check("plate", ["plate.length_m=0.04", "plate.particles_over_thickness=6",
                                *overrides], n_steps,
                      lambda st, sc: {"corrected": bool(sc.options.gradient_correction),
                                      "integrator": sc.options.integrator})


def sort_check(seed=7):
    """The GPU cell sort (cells, scan, place, order) against the CPU's counting sort, with
    the particles of each cell handed to the order kernel shuffled (as atomics may leave them)."""
    from sphcut_cli.engine import neighbours
    from sphcut_cli.engine.cuda_kernels import compile_kernels
    from sphcut_cli.engine.state import Grid
    from sphcut_cli.physics.build import PhysicsOptions
    from sphcut_cli.physics.layout import CASE, CELL, N_INT, N_STATE, PID, X, Y
    rng = np.random.default_rng(seed)
    n, grid = 300, Grid(0.0, 0.0, 0.1, 7, 5, 2)
    s = np.zeros((N_STATE, n))
    s[X], s[Y] = rng.uniform(-0.05, 0.75, n), rng.uniform(-0.05, 0.55, n)
    iv = np.zeros((N_INT, n), dtype=np.int64)
    iv[CASE] = rng.integers(0, 2, n)
    iv[PID] = rng.permutation(n) + 5       # ids out of memory order, some ids unused
    n_cells = grid.cells_per_case * grid.n_cases
    k = compile_kernels(PhysicsOptions(), 32)
    count = np.zeros(n_cells, dtype=np.int64)
    start, cursor, perm = (np.zeros(n_cells + 1, np.int64), np.zeros(n_cells, np.int64),
                           np.zeros(n, np.int64))
    gi, gf = grid.int_params(), grid.float_params()
    k.cells[(n + 127) // 128, 128](s, iv, gf, gi, count)
    k.scan[1, 32](count, start, cursor)
    k.place[(n + 127) // 128, 128](iv, cursor, perm)
    for c in range(n_cells):
        rng.shuffle(perm[start[c]:start[c + 1]])
    k.order[(n_cells + 127) // 128, 128](start, perm, iv)
    ref_iv = iv.copy()
    neighbours.assign_cells(s, ref_iv, gf, gi)
    ref_start, ref_perm = np.zeros(n_cells + 1, np.int64), np.zeros(n, np.int64)
    neighbours.counting_sort(ref_iv, ref_start, ref_perm, np.zeros(n_cells, np.int64),
                            np.zeros(int(iv[PID].max()) + 1, np.int64))
    print(json.dumps({"cells_equal": bool((iv[CELL] == ref_iv[CELL]).all()),
                      "start_equal": bool((start == ref_start).all()),
                      "perm_equal": bool((perm == ref_perm).all()),
                      "count_zeroed": bool((count == 0).all()),
                      "occupied_cells": int((np.diff(start) > 0).sum())}))


if __name__ == "__main__":
    if sys.argv[1] == "sort":
        sort_check()
    elif sys.argv[1] == "heat":
        heat_check(int(sys.argv[2]))
    elif sys.argv[1] == "plate":
        plate_check(int(sys.argv[2]), *sys.argv[3:])
    else:
        main(sys.argv[1], int(sys.argv[2]), *sys.argv[3:])
