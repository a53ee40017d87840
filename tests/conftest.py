import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"
sys.path.insert(0, str(ROOT))
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))

# `make test` runs the suite in one worker process per core (pytest -n auto): each worker's
# parallel loops then take one thread, so that the workers do not wait on each other's threads
# (a test that needs two threads sets them itself)
if os.environ.get("PYTEST_XDIST_WORKER"):
    import numba
    numba.set_num_threads(1)


def child_env(**extra):
    """The environment of a child process that runs sphcut: a worker's child takes the worker's
    one thread too (on every core it would contend with the other workers' threads, and numba's
    parallel loops then wait on each other)."""
    one = {"NUMBA_NUM_THREADS": "1"} if os.environ.get("PYTEST_XDIST_WORKER") else {}
    return dict(os.environ, **one, **extra)

# the files that take longest (seconds of one cold run on 2 cores, compilation included), run
# first: `make test` hands whole files to its workers in collection order
# (--no-loadscope-reorder), so that no long file starts when the other worker is nearly done
LONGEST_FIRST = (
    "validation/test_gray_2001_plate.py",    # 292
    "identify/test_identifiability.py",      # 226
    "validation/test_cutting.py",            # 208
    "validation/test_time_step.py",          # 176
    "engine/test_cuda.py",                   # 95
    "bench/test_gpu_check_script.py",        # 63
    "engine/test_cpu_vs_naive.py",           # 62
    "engine/test_compile_cache.py",          # 62
    "validation/test_energy_books.py",       # 60
    "validation/test_second_alloy.py",       # 53
    "validation/test_health_checks.py",      # 49
    "cli/test_crash_safety.py",              # 46
    "bench/test_bench.py",                   # 46
    "cli/test_experiments.py",               # 40
    "engine/test_artificial_stress.py",      # 38
    "cli/test_sweep.py",                     # 38
    "slurm/test_slurm_array.py",             # 37
)

assert all((ROOT / "tests" / name).exists() for name in LONGEST_FIRST), "a file named above moved"


def pytest_collection_modifyitems(items):
    rank = {(ROOT / "tests" / name).resolve(): k for k, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(Path(item.path).resolve(), len(rank)))   # stable
