"""Throughput of the bare time step: particle-steps per second of an engine on a scene.

Times engine.step only (no output rows, no health checks), after warm-up steps that include
the JIT compilation, with the device synchronised before the clock is read.
"""
import time

from ..scenes import build_scene
from ..simulate import make_engine


def cpu_ticks(stat_line=None):
    """(all CPU time, the part stolen by the hypervisor for other guests) in clock ticks since
    boot, from the first line of /proc/stat (user nice system idle iowait irq softirq steal),
    or None where there is none (not Linux)."""
    if stat_line is None:
        try:
            with open("/proc/stat") as f:
                stat_line = f.readline()
        except OSError:
            return None
    fields = stat_line.split()
    if not fields or fields[0] != "cpu":
        return None
    ticks = [int(v) for v in fields[1:9]]
    return sum(ticks), (ticks[7] if len(ticks) > 7 else 0)


def stolen_share(before, after):
    """The share of the machine's CPU time between two cpu_ticks() readings that a virtual
    machine's host gave to other guests: a throughput measured while it is large is the host's
    load, not the code's (None where unknown)."""
    if before is None or after is None or after[0] <= before[0]:
        return None
    return (after[1] - before[1]) / (after[0] - before[0])


def stolen_note(row):
    """', 40 % of the CPU time stolen by the host' where a measurement lost more than 5 %."""
    share = row.get("cpu_stolen_share")
    if not share or share <= 0.05:
        return ""
    return f", {100 * share:.0f} % of the CPU time stolen by the host"


def _sync(engine):
    if hasattr(engine, "synchronize"):
        engine.synchronize()


def step_throughput(case, engine_name="cpu", points=None, min_seconds=2.0, warmup=3,
                    max_steps=100_000):
    """Measure engine.step on the case's scene (a batch when points are given).

    Runs warm-up steps, then doubles the number of timed steps until a run lasts min_seconds.
    Returns n_particles, n_cases, steps, wall_s, particle_steps_per_s and the compile time.
    """
    scene = build_scene(case, points)
    state = scene.state()
    engine = make_engine(engine_name, scene.options)
    t0 = time.perf_counter()
    engine.prepare(state)
    t = 0.0
    for _ in range(warmup):
        engine.step(state, scene.dt, t)
        t += scene.dt
    _sync(engine)
    first = time.perf_counter() - t0
    steps = 8
    while True:
        ticks = cpu_ticks()
        t1 = time.perf_counter()
        for _ in range(steps):
            engine.step(state, scene.dt, t)
            t += scene.dt
        _sync(engine)
        wall = time.perf_counter() - t1
        stolen = stolen_share(ticks, cpu_ticks())
        if wall >= min_seconds or steps >= max_steps:
            break
        steps = min(max_steps, max(2 * steps, int(steps * 1.2 * min_seconds / max(wall, 1e-6))))
    return dict(engine=engine.name, precision=case.numerics.precision, n_particles=int(state.n),
                n_cases=int(scene.n_cases), steps=steps, wall_s=wall,
                particle_steps_per_s=state.n * steps / wall, steps_per_s=steps / wall,
                setup_and_compile_s=first, dt_s=scene.dt, n_steps_per_case=scene.n_steps,
                cpu_stolen_share=stolen)
