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
