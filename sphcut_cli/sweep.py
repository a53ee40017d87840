"""The μ0–q sweep: expand the grid, pick this shard's points, skip those already done, run the rest
in batches (one engine state per batch), keep a manifest. No numerics here.

Resume: a point is done when its result file exists with status "complete" (or "failed": a
deterministic failure is not retried unless asked) and the same case hash, μ0 and q. Result files
are written atomically, so a killed sweep leaves only whole files behind; a batch that was running
resumes from its last checkpoint.

Concurrency: a point is run only under an exclusive lock on its own lock file (flock, released by
the kernel when the holder dies), so two sweeps on one directory — shards of a job array, or the
same command started twice — never run or write the same point; each skips what the other holds.
"""
import fcntl
import json
import os
import re
import socket
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import h5py

from .case.load import case_to_toml, simulated_toml
from .results.atomic import remove_stale_temporaries, write_text_atomic
from .results.h5 import case_hash

MANIFEST = "manifest.json"


class SweepError(Exception):
    """Bad sweep arguments: one line."""


@dataclass(frozen=True)
class Point:
    index: int
    mu0: float
    q: float

    def file_name(self, case_name):
        return f"{case_name}_{self.index:03d}_mu0-{self.mu0:.6g}_q-{self.q:.6g}.h5"


def grid_points(case):
    """All (μ0, q) points of the case's grid, μ0-major, with their index."""
    mu0s, qs = case.sweep.axis("mu0"), case.sweep.axis("q")
    return [Point(i * len(qs) + j, float(m), float(q))
            for i, m in enumerate(mu0s) for j, q in enumerate(qs)]


def parse_shard(text, environ=None):
    """'K/N' (1 ≤ K ≤ N) → (K, N). None: from a Slurm job array when run in one (task K − 1 of
    SLURM_ARRAY_TASK_COUNT, counted from SLURM_ARRAY_TASK_MIN), else (1, 1)."""
    env = os.environ if environ is None else environ
    if text is None:
        if "SLURM_ARRAY_TASK_ID" not in env or "SLURM_ARRAY_TASK_COUNT" not in env:
            return 1, 1
        try:
            task, count = int(env["SLURM_ARRAY_TASK_ID"]), int(env["SLURM_ARRAY_TASK_COUNT"])
            first = int(env.get("SLURM_ARRAY_TASK_MIN", 0))
        except ValueError:
            raise SweepError("SLURM_ARRAY_TASK_ID/COUNT/MIN: not integers") from None
        if env.get("SLURM_ARRAY_TASK_STEP", "1") != "1" or not 0 <= task - first < count:
            raise SweepError(f"SLURM_ARRAY_TASK_ID={task}: expected a contiguous array of "
                             f"{count} tasks from {first}; pass --shard K/N instead")
        return task - first + 1, count
    m = re.fullmatch(r"\s*(\d+)\s*/\s*(\d+)\s*", text)
    if not m or not (1 <= int(m.group(1)) <= int(m.group(2))):
        raise SweepError(f"--shard: expected K/N with 1 ≤ K ≤ N (e.g. 2/5), got {text!r}")
    return int(m.group(1)), int(m.group(2))


def shard_points(points, k, n):
    """Shard k of n (1-based): every n-th point starting at k − 1, so shards balance."""
    return [p for p in points if p.index % n == k - 1]


def existing_status(path, digest, point):
    """Status of a result file for this case and point, or None if absent or not this point's."""
    try:
        with h5py.File(path, "r") as f:
            a = f.attrs
            if (a.get("case_hash") != digest or float(a.get("mu0", -1)) != point.mu0
                    or float(a.get("q", -1)) != point.q):
                return None
            status = a.get("status")
            return status.decode() if isinstance(status, bytes) else str(status)
    except (OSError, KeyError):
        return None


def write_manifest(out_dir, case, digest, points):
    """DIR/manifest.json, written atomically: the case, the grid and each point's file and
    status, read from the result files themselves (so concurrent shards never disagree)."""
    path = Path(out_dir) / MANIFEST
    statuses = {p.index: existing_status(Path(out_dir) / p.file_name(case.name), digest, p)
                for p in points}
    body = {"case_name": case.name, "case_hash": digest, "case_toml": case_to_toml(case),
            "experiment": None if case.experiment is None else
            {"Fc_N_per_mm": case.experiment.Fc_N_per_mm,
             "Ft_N_per_mm": case.experiment.Ft_N_per_mm,
             "Fc_uncertainty_N_per_mm": case.experiment.Fc_uncertainty_N_per_mm,
             "Ft_uncertainty_N_per_mm": case.experiment.Ft_uncertainty_N_per_mm,
             "steady_start_us": case.experiment.steady_start_us},
            "mu0": case.sweep.axis("mu0"), "q": case.sweep.axis("q"),
            "points": [{"index": p.index, "mu0": p.mu0, "q": p.q,
                        "file": p.file_name(case.name), "status": statuses.get(p.index)}
                       for p in points]}
    write_text_atomic(path, json.dumps(body, indent=1))


def plan(case, out_dir, shard=None, retry_failed=False):
    """(this shard's points to run, {index: status} of the points already done)."""
    k, n = parse_shard(shard)
    digest = case_hash(simulated_toml(case))
    todo, done = [], {}
    for p in shard_points(grid_points(case), k, n):
        status = existing_status(Path(out_dir) / p.file_name(case.name), digest, p)
        if status == "complete" or (status == "failed" and not retry_failed):
            done[p.index] = status
        else:
            todo.append(p)
    return todo, done


def memory_batch_limit(case, share=0.5):
    """How many grid points fit in one batch in `share` of this machine's memory."""
    from .case.models import BYTES_PER_PARTICLE, machine_memory_bytes
    per_point = case.particles() * BYTES_PER_PARTICLE
    return max(1, int(share * machine_memory_bytes() // per_point))


def runs_on_gpu(case):
    """True where the case's engine is the CUDA one (named, or "auto" with a GPU present)."""
    from .engine.cuda import gpu_available
    return case.numerics.engine == "cuda" or (case.numerics.engine == "auto" and gpu_available())


# On the CPU the points of a batch share one state, and beyond some 20 k particles its step
# waits on memory: two 41-row points (29 k particles) step 1.15x slower per particle than one,
# twenty-five 17-row points (48 k) 1.1-1.25x slower than ten (19 k), while a lone 17-row point
# (1.9 k) is slower than nine (docs/performance.md). The CPU batches points up to this many
# particles, and at least enough to give every thread a chunk of the pair loop.
CPU_BATCH_PARTICLES = 24_000


def cpu_threads():
    """The CPU engine's threads in this process (numba's)."""
    import numba
    return numba.get_num_threads()


def cpu_batch_limit(case, threads=None):
    """Points per batch on the CPU: as many as fit in CPU_BATCH_PARTICLES, and no fewer than
    the pair loop needs to give each of `threads` (cpu_threads(), where None) a chunk."""
    from .engine.chunks import CHUNKS
    if threads is None:
        threads = cpu_threads()
    return max(-(-threads // CHUNKS), int(CPU_BATCH_PARTICLES // case.particles()))


def batch_size(case, n_todo, device_free_bytes=None, threads=None):
    """(points per batch, a line saying why the sweep is split, or None): all of n_todo where
    they fit in half the host's memory and, on a GPU (device_free_bytes given), in the device's
    free memory, or on the CPU in cpu_batch_limit; fewer, and the line, where they do not."""
    from .engine.memory import DEVICE_SHARE, batch_device_bytes, points_that_fit
    size = min(n_todo, memory_batch_limit(case))
    if device_free_bytes is None:
        fit = cpu_batch_limit(case, threads)
        if fit >= size:
            return size, None
        return fit, (f"sweep: {n_todo} points on the CPU, in {-(-n_todo // fit)} batches of up to "
                     f"{fit} (a batch's step waits on memory beyond {CPU_BATCH_PARTICLES} "
                     f"particles)")
    from .scenes import build_scene
    one = build_scene(case, [(case.friction.mu0, case.friction.q)]).state()
    n_cells = one.grid.cells_per_case
    fit = points_that_fit(one.n, n_cells, device_free_bytes)
    if fit < 1:
        raise SweepError(f"workpiece.particles_over_height: one grid point needs "
                         f"{batch_device_bytes(one.n, n_cells) / 1e9:.3g} GB of GPU memory, "
                         f"more than {DEVICE_SHARE:.0%} of the {device_free_bytes / 1e9:.3g} GB "
                         f"free on the device")
    if fit >= size:
        return size, None
    need = batch_device_bytes(one.n * n_todo, n_cells * n_todo)
    batches = -(-n_todo // fit)
    return fit, (f"sweep: {n_todo} points need {need / 1e9:.3g} GB of GPU memory, "
                 f"{device_free_bytes / 1e9:.3g} GB are free: {batches} batches of up to {fit}")


@contextmanager
def point_locks(out_dir, case, points):
    """Hold the lock of each point that no other process holds; yields (held, busy), busy being
    {index: who holds it}."""
    held, busy, files = [], {}, []
    try:
        for p in points:
            path = Path(out_dir) / f".{Path(p.file_name(case.name)).stem}.lock"
            f = open(path, "a+")
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                f.seek(0)
                busy[p.index] = f.read().strip() or "another process"
                f.close()
                continue
            f.seek(0)
            f.truncate()
            f.write(f"pid {os.getpid()} on {socket.gethostname()}")
            f.flush()
            files.append(f)
            held.append(p)
        yield held, busy
    finally:
        for f in files:
            f.close()


def run_sweep(case, out_dir, shard=None, batch=0, retry_failed=False, progress=None,
              plots=True, on_batch=None, on_plan=None, checkpoint_every_s=300.0, say=None,
              device_free_bytes=None):
    """Run the points of this shard not yet done, `batch` at a time (0: all in one batch, or as
    many as fit in half the machine's memory and, on a GPU, in the device's free memory:
    device_free_bytes, read from the device when None; on the CPU, batch_size's cpu_batch_limit;
    say(line) hears why a sweep is split),
    checkpointing each batch every checkpoint_every_s of wall time (None: never).
    Returns (CaseResults of the points run now, {index: status} of those skipped, {index: who}
    of those another process was running)."""
    from .simulate import run_case
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(out_dir)
    points = grid_points(case)
    digest = case_hash(simulated_toml(case))
    todo, done = plan(case, out_dir, shard, retry_failed)
    if on_plan is not None:
        on_plan(todo, done)
    write_manifest(out_dir, case, digest, points)
    if batch > 0:
        size = batch
    else:
        if device_free_bytes is None and todo and runs_on_gpu(case):
            from .engine.memory import device_free_bytes as free
            device_free_bytes = free()
        size, why = batch_size(case, len(todo), device_free_bytes)
        if why is not None and say is not None:
            say(why)
    results, elsewhere = [], {}
    for start in range(0, len(todo), max(size, 1)):
        with point_locks(out_dir, case, todo[start:start + size]) as (held, busy):
            elsewhere.update(busy)
            chunk = []
            for p in held:   # another sweep may have finished it since the plan
                status = existing_status(out_dir / p.file_name(case.name), digest, p)
                if status == "complete" or (status == "failed" and not retry_failed):
                    done[p.index] = status
                else:
                    chunk.append(p)
            if not chunk:
                continue
            names = [Path(p.file_name(case.name)).stem for p in chunk]
            batch_results = run_case(case, out_dir, progress=progress, plots=plots,
                                     points=[(p.mu0, p.q) for p in chunk], names=names,
                                     checkpoint_every_s=checkpoint_every_s,
                                     stop_when_steady=True)
        results.extend(batch_results)
        write_manifest(out_dir, case, digest, points)
        if on_batch is not None:
            on_batch(batch_results)
    return results, done, elsewhere


class SweepPace:
    """A sweep's wall time since its plan, and what the points it has still to run would take
    at the pace of those it has run (for a batch job's time limit; a cut's cost is its
    particles × steps, the same for every point of a grid)."""

    def plan(self, name, directory, todo, done):
        """Start the clock on a sweep's plan (its points to run, those done before); its line."""
        self.start, self.todo, self.run = time.monotonic(), len(todo), 0
        return (f"sweep {name}: {len(todo) + len(done)} point(s) in this shard, {len(done)} "
                f"already done, {len(todo)} to run → {directory} ({cpu_threads()} CPU "
                f"thread(s))")

    def after(self, n_run):
        """The line after a batch of n_run points (None once every point has run)."""
        self.run += n_run
        left = self.todo - self.run
        if left <= 0 or self.run == 0:
            return None
        spent = time.monotonic() - self.start
        return (f"  {self.run} of {self.todo} point(s) run in {duration_text(spent)}; the other "
                f"{left} at this pace: about {duration_text(spent / self.run * left)} more")


def duration_text(seconds):
    """A wall time for a log line: seconds, minutes or hours."""
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


def verify_optimum(result_dir, body, progress=None):
    """Re-simulate the sweep's case at the fitted (μ0, q) into DIR/verify/ and add the simulated
    forces and Eq. (17) errors to the fit body (and fit.json). Here, in the sweep layer, so that
    identify only reads results."""
    import tomllib

    from .case.load import validate
    from .identify.fit import write_fit
    from .identify.steady import steady_forces
    from .identify.surface import relative_errors
    from .results.h5 import read_result
    from .simulate import run_case
    manifest = json.loads((Path(result_dir) / "manifest.json").read_text())
    case = validate(tomllib.loads(manifest["case_toml"]), source=f"{result_dir}/manifest.json")
    name = f"{case.name}_verify_mu0-{body['mu0']:.4g}_q-{body['q']:.4g}"
    (res,) = run_case(case, Path(result_dir) / "verify", progress=progress,
                      points=[(body["mu0"], body["q"])], names=[name])
    exp = body["experiment"]
    verify = dict(file=str(res.path), status=res.status, failure_reason=res.failure_reason)
    if res.status == "complete":
        named = exp.get("steady_start_us")
        _, hist, _ = read_result(res.path)
        f = steady_forces(hist, None if named is None else named * 1e-6)
        dfc, dft, df = relative_errors(f["Fc"], f["Ft"], exp["Fc_N_per_mm"], exp["Ft_N_per_mm"])
        verify.update(Fc=f["Fc"], Ft=f["Ft"], err_Fc=float(dfc), err_Ft=float(dft),
                      err_F=float(df))
    body["verify"] = verify
    write_fit(result_dir, body)
    return verify
