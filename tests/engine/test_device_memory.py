"""A sweep on a GPU is sized by the device's free memory, not the host's, and a failed device
allocation or launch is one line with exit status 1 that leaves the batch's points to resume.
Without a GPU, through the same sizing function fed a stated device memory."""
import json

import pytest
from typer.testing import CliRunner

from sphcut_cli.case.load import load_case
from sphcut_cli.cli import app
from sphcut_cli.engine import cuda
from sphcut_cli.engine.memory import DEVICE_SHARE, batch_device_bytes
from sphcut_cli.engine.neighbour_lists import neighbour_capacity
from sphcut_cli.scenes import build_scene
from sphcut_cli.sweep import SweepError, batch_size, cpu_batch_limit, run_sweep
from tests.conftest import CASES

QUICK = CASES / "ti6al4v-quick.toml"
SMALL = ["workpiece.length_mm=0.7", "cut.length_mm=0.05", "output.history_rows=20",
         "output.snapshots=0"]


def one_point():
    case = load_case(QUICK, SMALL)
    return case, build_scene(case, [(0.81, 5.03)]).state()


def test_device_bytes_count_the_arrays_the_cuda_engine_allocates():
    _, st = one_point()
    n, cells = st.n, st.grid.cells_per_case
    copied = sum(getattr(st, k).nbytes for k in ("s", "s0", "d", "aux", "cont", "iv"))
    spares = sum(getattr(st, k).nbytes for k in cuda.REORDERED)
    sort = 2 * n * 8 + (cells + (cells + 1) + cells) * 8      # perm, where; count, start, cursor
    # neighbour counts, cursor, starts, reference positions, the drift; the lists' entries
    lists = (n + n + (n + 1) + 2 * n + 1) * 8 + neighbour_capacity(n, 3.2) * 8
    assert batch_device_bytes(n, cells) == pytest.approx(copied + spares + sort + lists, abs=16)


def test_a_sweep_that_does_not_fit_the_device_is_split_and_says_so():
    case, st = one_point()
    per_point = batch_device_bytes(st.n, st.grid.cells_per_case)
    free = 10 * per_point / DEVICE_SHARE + 1.0           # room for 10 points, by hand
    size, why = batch_size(case, 25, free)
    assert size == 10
    assert why.startswith("sweep: 25 points need") and "3 batches of up to 10" in why
    assert batch_size(case, 25, 100 * free) == (25, None)
    # the CPU: 24 000 particles a batch, by hand 17 × (0.7 / 0.01875 + 1) × 1.6 ≈ 1 043 a point
    # (the workpiece and the thermal tool) → 23 points, and 12 with nothing to fit
    assert batch_size(case, 12, None, threads=1) == (12, None)
    size, why = batch_size(case, 25, None, threads=1)
    assert size == 23 and "2 batches of up to 23" in why
    with pytest.raises(SweepError, match="particles_over_height: one grid point needs"):
        batch_size(case, 25, 0.5 * per_point)


def test_the_cpu_batches_points_up_to_a_state_that_does_not_wait_on_memory():
    """The paper's case, 41 rows: one point (~17.5 k particles, by hand 41 × (2.0 / 0.0075 + 1)
    × 1.6) a batch on 2 threads; on 8, four points, a chunk of the pair loop for each thread
    (two chunks a point)."""
    case = load_case(CASES / "ti6al4v.toml", [])
    assert case.particles() == pytest.approx(41 * (2.0 / 0.0075 + 1) * 1.6)
    assert cpu_batch_limit(case, threads=2) == 1
    assert cpu_batch_limit(case, threads=8) == 4
    assert batch_size(case, 25, None, threads=2)[0] == 1


class FailingDevice:
    """The CPU engine whose device allocation fails as an out-of-memory GPU's would."""
    name = "cuda"

    def __init__(self, options):
        from sphcut_cli.engine.cpu import CpuEngine
        self.cpu = CpuEngine(options)

    def prepare(self, state):
        from numba.cuda.cudadrv.driver import CudaAPIError
        with cuda.device_errors("allocating the state", state.n):
            raise CudaAPIError(2, "Call to cuMemAlloc results in CUDA_ERROR_OUT_OF_MEMORY")

    def __getattr__(self, name):
        return getattr(self.cpu, name)


def test_a_failed_device_allocation_is_one_line_exit_1_and_the_points_resume(tmp_path,
                                                                             monkeypatch):
    import sphcut_cli.simulate as simulate
    tiny = [a for k in SMALL + ["workpiece.particles_over_height=13", "sweep.mu0=[0.2, 0.8]",
                                "sweep.q=[5.0]"] for a in ("--set", k)]
    monkeypatch.setattr(simulate, "make_engine", lambda name, options: FailingDevice(options))
    r = CliRunner().invoke(app, ["sweep", str(QUICK), "--out", str(tmp_path), *tiny])
    assert r.exit_code == 1
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("sphcut:")]
    assert len(lines) == 1 and "CUDA engine: allocating the state failed" in lines[0]
    assert "CUDA_ERROR_OUT_OF_MEMORY" in lines[0] and "Traceback" not in r.output
    assert not list(tmp_path.glob("*.h5"))
    monkeypatch.undo()
    # run again on a device with room for one point at a time: split, said, and all complete
    case = load_case(QUICK, tiny[1::2])
    st = build_scene(case, [(0.81, 5.03)]).state()
    free = 1.5 * batch_device_bytes(st.n, st.grid.cells_per_case) / DEVICE_SHARE
    said = []
    results, done, _ = run_sweep(case, tmp_path, device_free_bytes=free, say=said.append,
                                 plots=False)
    assert len(said) == 1 and "2 batches of up to 1" in said[0]
    assert [r.status for r in results] == ["complete", "complete"] and not done
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert len(manifest["points"]) == 2 and len(list(tmp_path.glob("*.h5"))) == 2
