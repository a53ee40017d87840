"""The time loop, in one place: steps, output intervals, health checks."""
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from ..physics.layout import CASE
from .health import Failure, HealthLimits, case_index, check_case


@dataclass
class CaseRun:
    status: str = "running"
    failure: object = None
    stopped_at_step: int = None   # where stop() ended it early (its forces steady)


@dataclass
class RunStats:
    n_steps: int = 0
    wall_time_s: float = 0.0
    particle_steps: float = 0.0
    cases: list = field(default_factory=list)

    timed_s: float = 0.0
    resumed_at_step: int = 0

    @property
    def particle_steps_per_s(self):
        """Throughput after the first (compiling) step, output and health checks included."""
        return self.particle_steps / self.timed_s if self.timed_s > 0 else 0.0


def output_steps(n_steps, n_rows):
    """Steps after which output rows are taken: n_rows evenly spaced, the last at n_steps."""
    n_rows = max(1, min(n_rows, n_steps))
    return sorted(set(int(round(k * n_steps / n_rows)) for k in range(1, n_rows + 1)))


def run(engine, state, dt, n_steps, n_rows, observe, dx, limits=HealthLimits(), progress=None,
        on_failure=None, checkpoint=None, stop=None, bonds=None):
    """Advance state for n_steps of dt; call observe(host, t, step, active, groups) at each row,
    groups being the particle indices of each case.

    observe returns, per case, the mechanical energy and the work done on the case from outside
    so far (J/m); the energy is checked against the initial energy plus that work.
    Cases that fail are reported (on_failure(host, case, sel, t, failure) sees the state that
    failed) and no longer observed; the run stops when none is left.
    checkpoint (results.checkpoint.Checkpointer): resume from it when it holds this run, and
    save to it whenever it is due; a resumed run takes the same steps as an uninterrupted one.
    stop(case) → True ends a sound case early, at an output row (complete, stopped_at_step set).
    A case that has failed or stopped leaves the batch: its particles are dropped, and the
    rest go on without them. bonds: each case's elastic bonds at the start (separation), or None.
    """
    n_cases = state.grid.n_cases
    stats = RunStats(cases=[CaseRun() for _ in range(n_cases)])
    resumed = checkpoint.resume(state) if checkpoint is not None else None
    engine.prepare(state)
    wall_before = 0.0
    if resumed is None:
        host = engine.host(state)
        e0 = np.asarray(observe(host, 0.0, 0, _active(stats), case_index(host, n_cases)),
                        float)[:, 0]
        step = 0
    else:
        step, e0, saved_cases, wall_before = resumed
        stats.cases = [CaseRun(c["status"], None if c["failure"] is None else
                               Failure(**c["failure"]), c.get("stopped_at_step"))
                       for c in saved_cases]
        stats.resumed_at_step = step
    rows = output_steps(n_steps, n_rows)
    t_start = time.perf_counter()
    t_timed, timed_steps = None, 0   # throughput excludes step 1 (JIT compilation)
    for row_step in rows:
        if row_step <= step:
            continue
        while step < row_step:
            engine.step(state, dt, step * dt)
            step += 1
            if t_timed is None:
                t_timed = time.perf_counter()
            else:
                timed_steps += state.n
            if checkpoint is not None and step < row_step and checkpoint.due():
                checkpoint.save(engine.host(state), step, e0, _saved(stats),
                                wall_before + time.perf_counter() - t_start)
        t = step * dt
        host = engine.host(state)
        active = _active(stats)
        groups = case_index(host, n_cases)
        energy, work_in = np.asarray(observe(host, t, step, active, groups), dtype=float).T
        for c, sel in enumerate(groups):
            if not active[c]:
                continue
            fail = check_case(host, sel, state.grid, dx, limits, energy[c], e0[c] + work_in[c],
                              t, step, None if bonds is None else bonds[c])
            if fail is not None:
                stats.cases[c] = CaseRun("failed", fail)
                if on_failure is not None:
                    on_failure(host, c, sel, t, fail)
            elif stop is not None and stop(c):
                stats.cases[c] = CaseRun("complete", None, step)
        still = _active(stats)
        finished = [c for c in range(n_cases) if active[c] and not still[c]]
        if finished and any(still):
            state.keep(np.isin(host.iv[CASE], finished, invert=True))
            engine.prepare(state)
        if progress is not None:
            progress(step, n_steps)
        if not any(_active(stats)):
            break
        if checkpoint is not None and checkpoint.due():
            checkpoint.save(host, step, e0, _saved(stats),
                            wall_before + time.perf_counter() - t_start)
    stats.n_steps = step
    t_end = time.perf_counter()
    stats.wall_time_s = wall_before + t_end - t_start
    stats.particle_steps = timed_steps
    stats.timed_s = t_end - t_timed if t_timed is not None else 0.0
    for c in stats.cases:
        if c.status == "running":
            c.status = "complete"
    return stats


def _saved(stats):
    return [dict(status=c.status, failure=None if c.failure is None else asdict(c.failure),
                 stopped_at_step=c.stopped_at_step) for c in stats.cases]


def _active(stats):
    return [c.status == "running" for c in stats.cases]
