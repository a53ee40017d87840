"""A peer in the same run: PySPH's colliding-rings example and sphcut's rings case at the same
size (Gray, Monaghan & Swift 2001: dx = 0.5 mm, 0.059 c0), alternated, medians compared.

PySPH is not a dependency: point SPHCUT_PYSPH_PYTHON at an interpreter that has it (docs/performance.md,
"A peer in the same run"), or have it importable here. PySPH's time loop is timed by PySPH itself
("Run took"), without its compilation; sphcut's loop likewise excludes the first (compiling) step.
PySPH's scheme evaluates forces twice a step (predict–evaluate–correct), sphcut's once: both
ratios are reported.
"""
import os
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from .speed import cpu_ticks, stolen_share

CASES = Path(__file__).resolve().parents[2] / "cases"
PYSPH_DT = 1e-8   # the example's fixed time step [s]
STEPS = {"tiny": 30, "quick": 600, "full": 2000}
REPEATS = {"tiny": 1, "quick": 3, "full": 5}


def pysph_python():
    """An interpreter with PySPH, or None."""
    exe = os.environ.get("SPHCUT_PYSPH_PYTHON", sys.executable)
    try:
        r = subprocess.run([exe, "-c", "import pysph"], capture_output=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return exe if r.returncode == 0 else None


def _pysph_once(exe, steps, tmp):
    cmd = [exe, "-m", "pysph.examples.solid_mech.rings", "--max-steps", str(steps),
           "--disable-output", "-d", str(Path(tmp) / "pysph")]
    if os.cpu_count() > 1:   # all cores, as sphcut's loops use them
        cmd.append("--openmp")
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=3600,
                       env=dict(os.environ, OMP_NUM_THREADS=str(os.cpu_count())))
    text = r.stdout + r.stderr
    took = re.search(r"Run took:\s*([0-9.eE+-]+)\s*sec", text)
    n = re.search(r"with\s+(\d+)\s+particles", text)
    if r.returncode != 0 or not took:
        raise RuntimeError(f"PySPH rings failed (exit {r.returncode}): {text[-400:]}")
    return int(n.group(1)) if n else None, steps, float(took.group(1))


def _sphcut_once(steps, tmp, k):
    from ..case.load import load_case
    from ..scenes import build_scene
    from ..simulate import run_case
    case = load_case(CASES / "validation" / "rings.toml", ["output.snapshots=0",
                                                          "output.history_rows=2"])
    dt = build_scene(case).dt
    case = load_case(CASES / "validation" / "rings.toml",
                     ["output.snapshots=0", "output.history_rows=2",
                      f"rings.end_time_s={steps * dt}"])
    (res,) = run_case(case, Path(tmp) / f"sphcut{k}", plots=False)
    return res.n_particles, res.n_steps, res.particle_steps_per_s


def compare_rings(suite, say=print):
    exe = pysph_python()
    if exe is None:
        return dict(skipped="PySPH is not installed here (set SPHCUT_PYSPH_PYTHON to a Python "
                            "that has it; docs/performance.md)")
    steps, repeats = STEPS[suite], REPEATS[suite]
    ours, theirs = [], []
    ticks = cpu_ticks()
    with tempfile.TemporaryDirectory() as tmp:
        _pysph_once(exe, 2, tmp)             # compile PySPH's generated code before timing
        for k in range(repeats):             # alternate, so drifting machine load hits both
            n, m, pps = _sphcut_once(steps, tmp, k)
            ours.append(pps)
            n_p, m_p, took = _pysph_once(exe, steps, tmp)
            theirs.append(n_p * m_p / took)
            say(f"peer rings, round {k + 1}: sphcut {pps:.3g}, PySPH {theirs[-1]:.3g} "
                f"particle-steps/s ({n} vs {n_p} particles)")
    a, b = statistics.median(ours), statistics.median(theirs)
    return dict(case="rings dx = 0.5 mm (Gray 2001)", sphcut_particles=n, pysph_particles=n_p,
                steps=steps, repeats=repeats, sphcut_particle_steps_per_s=ours,
                pysph_particle_steps_per_s=theirs, ratio=a / b,
                ratio_per_force_evaluation=a / (2 * b), pysph_python=exe,
                cpu_stolen_share=stolen_share(ticks, cpu_ticks()))
