"""One job: case → scene → engine → stepper → result files. The glue, no numerics."""
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import __version__
from .case.load import case_to_toml, simulated_toml
from .engine import books, stepper
from .engine.health import case_index, paired_particles
from .engine.separation import initial_bonds
from .identify.steady import steady_enough, steady_forces
from .physics.layout import EPS, PID, RHO, T, VX, VY, X, Y
from .results.h5 import case_hash, write_result
from .results.xdmf import write_xdmf
from .scenes import build_scene


def make_engine(name, options):
    """The engine a case names: "auto" is the GPU where numba-cuda sees one, else the CPU."""
    from .engine.cuda import gpu_available
    if name == "cuda" or (name == "auto" and gpu_available()):
        from .engine.cuda import CudaEngine
        return CudaEngine(options)
    from .engine.cpu import CpuEngine
    return CpuEngine(options)


def snapshot_fields(st, sel, derived, body_of, density_scale=1.0):
    order = sel[np.argsort(st.iv[PID, sel])]
    s = st.s
    return {"x": s[X, order], "y": s[Y, order], "vx": s[VX, order], "vy": s[VY, order],
            "rho": s[RHO, order] / density_scale, "p": derived[0, order], "mises": derived[1, order],
            "eps_pl": s[EPS, order], "T": s[T, order],
            "body": body_of[st.iv[PID, order]].astype(np.int32),
            "id": st.iv[PID, order].astype(np.int64)}


@dataclass
class CaseResult:
    name: str
    path: Path
    status: str
    failure_reason: str
    n_particles: int
    n_steps: int
    dt_s: float
    wall_time_s: float
    particle_steps_per_s: float
    params: dict
    forces: dict = None   # steady Fc, Ft (N/mm) of a cut
    stopped_when_steady: bool = False   # its forces were steady before the planned end

    def summary(self):
        d = dict(vars(self))
        d["path"] = str(self.path)
        return d


def run_case(case, out_dir, progress=None, plots=True, points=None, names=None,
             checkpoint_every_s=None, stop_when_steady=False):
    """Run every case of the scene's batch — for a cut, the grid points [(μ0, q), …] (default:
    the case's own friction) — and write one result file each (HDF5, its XDMF index and, for a
    cut, PNG plots), named names[c] (default: the case name); return CaseResults.

    checkpoint_every_s: save a checkpoint of the batch at this wall-clock interval and resume
    from one left by a killed run (None: neither). stop_when_steady: end each cut once its
    forces are steady, where the case's cut.stop_when_steady does not say otherwise."""
    scene = build_scene(case, points)
    engine = make_engine(case.numerics.engine, scene.options)
    state = scene.state()
    n_cases = scene.n_cases
    body_of = np.asarray(scene.body)
    rows = {c: {"time": []} for c in range(n_cases)}
    snaps = {c: [] for c in range(n_cases)}
    n_rows = case.output.history_rows
    out_steps = stepper.output_steps(scene.n_steps, n_rows)
    snap_steps = set()
    if case.output.snapshots:
        snap_steps = {0} | {out_steps[k - 1] for k in
                            stepper.output_steps(len(out_steps), case.output.snapshots)}
    heat0, energy0 = {}, {}
    last_good, previous_good = {}, {}   # fields at the last two rows of each case

    def observe(st, t, step, active, groups):
        derived = engine.derived(state)
        e = np.zeros((n_cases, 2))
        for c, sel in enumerate(groups):
            kin, ela = books.kinetic_energy(st, sel), books.elastic_energy(derived, sel)
            work_in = scene.work_in(st, sel) if scene.work_in else 0.0
            booked = books.booked_energy(st, sel, kin + ela) if scene.limits.booked else None
            e[c] = kin + ela if booked is None else booked, work_in
            if step == 0:
                energy0[c] = float(e[c, 0])
            heat = books.heat_content(st, sel)
            if step == 0:
                heat0[c] = heat
            if not active[c]:
                continue
            fields = snapshot_fields(st, sel, derived, body_of, scene.density_scale)
            if step in snap_steps:
                snaps[c].append((t, fields))
            previous_good[c], last_good[c] = last_good.get(c), (t, fields)
            if step == 0:
                continue
            r = rows[c]
            r["time"].append(t)
            for name, val in (("kinetic_energy", kin), ("internal_energy", ela),
                              ("paired_particles", paired_particles(st, sel, scene.dx,
                                                                    scene.limits)),
                              ("plastic_work", books.plastic_work(st, sel)),
                              ("return_work", books.return_work(st, sel)),
                              ("heat_to_boundary", books.heat_to_boundary(st, sel)),
                              ("heat", heat - heat0[c])):
                r.setdefault(name, []).append(val)
            if scene.options.energy_books:
                r.setdefault("viscous_work", []).append(books.viscous_work(st, sel))
                r.setdefault("artificial_stress_work", []).append(
                    books.artificial_stress_work(st, sel))
            if booked is not None:   # what the books hold beyond what was put in
                r.setdefault("energy_balance", []).append(booked - energy0[c] - work_in)
            for name, (_, fn) in scene.histories.items():
                r.setdefault(name, []).append(fn(st, sel, t, r))
        return e

    def on_failure(st, c, sel, t, failure):
        # kept to be looked at: the last good state (the row before) and the state that failed
        good = previous_good.get(c)
        if good is not None and (not snaps[c] or snaps[c][-1][0] < good[0]):
            snaps[c].append(good)
        if not snaps[c] or snaps[c][-1][0] != t:
            snaps[c].append(last_good[c])

    names_out = names or [case.name if n_cases == 1 else f"{case.name}-{c}"
                          for c in range(n_cases)]
    checkpoint = None
    if checkpoint_every_s is not None:
        from .results.checkpoint import Checkpointer, checkpoint_path
        path, key = checkpoint_path(out_dir, case_hash(simulated_toml(case)), names_out)
        checkpoint = Checkpointer(path, key, checkpoint_every_s,
                                  *_job_codec(rows, snaps, heat0, energy0, last_good))
    planned_end_s = scene.n_steps * scene.dt
    stop = steady_stop(case, rows, stop_when_steady, planned_end_s)
    bonds = [initial_bonds(state, sel, scene.dx) for sel in case_index(state, n_cases)]
    stats = stepper.run(engine, state, scene.dt, scene.n_steps, n_rows, observe, scene.dx,
                        limits=scene.limits, progress=progress, on_failure=on_failure,
                        checkpoint=checkpoint, stop=stop, bonds=bonds)
    units = {"time": "s", "kinetic_energy": "J/m", "internal_energy": "J/m",
             "plastic_work": "J/m", "return_work": "J/m", "viscous_work": "J/m",
             "energy_balance": "J/m",
             "artificial_stress_work": "J/m", "heat": "J/m", "paired_particles": "1",
             "heat_to_boundary": "J/m"}
    units.update({k: u for k, (u, _) in scene.histories.items()})
    toml_text, digest = case_to_toml(case), case_hash(simulated_toml(case))
    results = []
    counts = np.bincount(scene.case, minlength=n_cases)
    for c in range(n_cases):
        run_c = stats.cases[c]
        params = scene.case_params[c]
        name = names_out[c]
        path = Path(out_dir) / f"{name}.h5"
        reason = run_c.failure.reason() if run_c.failure else ""
        n_steps = run_c.stopped_at_step if run_c.stopped_at_step is not None else stats.n_steps
        pps = stats.particle_steps_per_s
        attrs = dict(sphcut_version=__version__, case_toml=toml_text, case_hash=digest,
                     engine=engine.name, precision=case.numerics.precision, status=run_c.status,
                     failure_reason=reason, n_particles=int(counts[c]), n_steps=n_steps,
                     stopped_when_steady=run_c.stopped_at_step is not None,
                     planned_end_s=planned_end_s,
                     resumed_at_step=stats.resumed_at_step,
                     dt_s=scene.dt, dx_m=scene.dx, wall_time_s=stats.wall_time_s,
                     particle_steps_per_s=pps, **tool_attrs(scene.tool), **params)
        write_result(path, attrs, rows[c], units, snaps[c])
        write_xdmf(path)
        if case.scene == "orthogonal_cut" and plots:
            from .plots import cutting_plots
            exp = case.experiment
            cutting_plots(path, None if exp is None else
                          {"Fc": exp.Fc_N_per_mm, "Ft": exp.Ft_N_per_mm})
        forces = None
        if case.scene == "orthogonal_cut" and rows[c]["time"]:
            forces = steady_forces(rows[c], case.steady_start_s(), planned_end_s)
        results.append(CaseResult(name, path, run_c.status, reason, int(counts[c]),
                                  n_steps, scene.dt, stats.wall_time_s, pps, params,
                                  forces, run_c.stopped_at_step is not None))
    if checkpoint is not None:
        checkpoint.remove()
    return results


def tool_attrs(tool):
    """The rigid tool's record as result attributes tool_<field> (SI), for plots of its outline
    at any time: tip at (tool_tip_x0 + tool_speed t, tool_tip_y0). None: no attributes."""
    if tool is None:
        return {}
    return {f"tool_{k}": float(tool[0][k]) for k in tool.dtype.names}


def steady_stop(case, rows, default, planned_end_s):
    """stop(c) for the time loop: True once cut c's forces are steady (None: the case does not
    stop early); planned_end_s, the whole cut's time, places the steady window's start."""
    if case.scene != "orthogonal_cut":
        return None
    cut = case.cut
    if not (default if cut.stop_when_steady is None else cut.stop_when_steady):
        return None
    start = case.steady_start_s()
    speed = cut.speed_m_per_min / 60.0

    def stop(c):
        return steady_enough(rows[c], speed, cut.steady_window_mm, cut.steady_tolerance, start,
                             planned_end_s)
    return stop


def _job_codec(rows, snaps, heat0, energy0, last_good):
    """(dump, load) of what run_case gathers, for the checkpoint: rows, heat0 and energy0 as
    JSON (floats round-trip exactly), snapshot fields as arrays."""
    def dump():
        arrays, index = {}, {}
        for c, items in list(snaps.items()) + [(f"good{c}", [v]) for c, v in last_good.items()
                                               if v is not None]:
            index[str(c)] = []
            for k, (t, fields) in enumerate(items):
                index[str(c)].append([t, sorted(fields)])
                arrays.update({f"{c}/{k}/{name}": v for name, v in fields.items()})
        meta = dict(rows={str(c): r for c, r in rows.items()},
                    heat0={str(c): v for c, v in heat0.items()},
                    energy0={str(c): v for c, v in energy0.items()}, snaps=index)
        return meta, arrays

    def load(meta, arrays):
        for c, r in meta["rows"].items():
            rows[int(c)] = r
        heat0.update({int(c): v for c, v in meta["heat0"].items()})
        energy0.update({int(c): v for c, v in meta.get("energy0", {}).items()})
        for key, items in meta["snaps"].items():
            got = [(t, {name: arrays[f"{key}/{k}/{name}"] for name in names})
                   for k, (t, names) in enumerate(items)]
            if key.startswith("good"):
                last_good[int(key[4:])] = got[0]
            else:
                snaps[int(key)] = got
    return dump, load

