#!/usr/bin/env bash
# On a GPU machine with nothing downloadable (Python 3.12, numba and numba-cuda preinstalled):
# install the few pure/compiled wheels sphcut needs beyond that image from gpu-wheels/ (made on a
# connected machine by `make gpu-wheels`), then run the GPU check. Output under ${OUT:-gpu-check}.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! python3 -c "import pydantic, tomli_w" 2>/dev/null; then
    python3 -m pip install --quiet --no-index --find-links gpu-wheels pydantic tomli-w
fi
export NUMBA_CUDA_LOW_OCCUPANCY_WARNINGS=0 NUMBA_CACHE_DIR=${TMPDIR:-/tmp}/sphcut-numba-cache
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader || true
python3 -c "import numba, numba_cuda; print('numba', numba.__version__, 'numba-cuda', numba_cuda.__version__)"
exec python3 scripts/gpu_check.py --out "${OUT:-gpu-check}" "$@"
