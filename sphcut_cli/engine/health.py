"""Health checks run at every output interval; a failing case is stopped with a reason that names
the check, and where (particle ids and positions). Nothing is dropped or patched over.
"""
from dataclasses import dataclass, field

import numpy as np

from ..physics.layout import (
    CASE, DEPTH, FIXED_VELOCITY, FLAGS, MAT, MAT_RHO0, MINDIST, N_INTEGRATED, PID,
    RETURN_MAPPING_FAILED, RHO, STATUS, X, Y,
)
from .separation import pieces, unborne_strain

FIELD_NAMES = ["x", "y", "vx", "vy", "rho", "Sxx", "Sxy", "Syy", "Szz", "T"]


@dataclass(frozen=True)
class HealthLimits:
    """Thresholds; each one names a way SPH solid runs are known to fail."""

    min_spacing_fraction: float = 0.3     # nearest neighbour closer than this × dx: clumping
    density_ratio: tuple = (0.5, 2.0)     # ρ/ρ0 outside this: a particle crushed or torn off
    # mechanical energy above (1 + this) × (E0 + work in); the measured energy omits the
    # artificial-stress potential, which swings by ~10 % in the plate test, hence 0.25
    energy_growth: float = 0.25
    # with the energy books (numerics.energy_books) the energy checked is the booked energy,
    # which closes to 0.3 % in the cut and 0.1 % in the plate and rings: a tighter margin
    booked: bool = False
    books_margin: float = 0.05
    # False: pairs closer than min_spacing are counted (the `paired_particles` history), not fatal;
    # for cutting, where single pairs form at the tool edge's stagnation point and the run goes on
    spacing_fatal: bool = True
    # a particle this deep inside the rigid tool (× dx) is escaping through it: the penalty
    # cannot hold it (speed or load too high for α_c m/dt²)
    max_penetration_fraction: float = 0.5
    # elastic bodies must stay whole (engine.separation): strain of a particle's neighbourhood
    # that its stress does not carry, above this, is a body coming apart (measured: ≤ 0.09 in
    # the sound plate and rings, 0.14 in the plate that tears at its clamp 0.04 s in, 0.26 in
    # the fine rings just before their particles pair); None: not checked
    max_unborne_strain: float = 0.15
    # a plastic body (the cut's workpiece) counted in pieces: a piece besides the largest with
    # more particles than this is a chip or workpiece come apart; None: not checked
    max_detached_particles: int = None


@dataclass
class Failure:
    check: str
    message: str
    time_s: float
    step: int
    particles: list = field(default_factory=list)

    def reason(self):
        return f"{self.check}: {self.message} at t = {self.time_s:.6g} s (step {self.step})"


def _where(st, idx, limit=5):
    idx = np.asarray(idx)[:limit]
    return [dict(id=int(st.iv[PID, i]), x=float(st.s[X, i]), y=float(st.s[Y, i])) for i in idx]


def _describe(st, idx):
    pts = ", ".join(f"#{p['id']} at ({p['x']:.4g}, {p['y']:.4g}) m" for p in _where(st, idx, 3))
    more = f" and {len(idx) - 3} more" if len(idx) > 3 else ""
    return pts + more


def check_case(st, sel, grid, dx, limits, energy, energy_budget, t, step, bonds=None):
    """The first failing check for the particles sel of one case, or None; bonds: the case's
    elastic bonds at the start (separation.initial_bonds), for the separation check."""
    s, iv = st.s, st.iv
    bad = ~np.isfinite(s[:N_INTEGRATED, sel])
    if bad.any():
        f_idx, p_idx = np.nonzero(bad)
        idx = sel[np.unique(p_idx)]
        names = sorted({FIELD_NAMES[k] for k in f_idx})
        return Failure("non_finite", f"{'/'.join(names)} not finite at {len(idx)} particle(s): "
                       f"{_describe(st, idx)}", t, step, _where(st, idx))
    x, y = s[X, sel], s[Y, sel]
    out = (x < grid.xmin) | (x > grid.xmax) | (y < grid.ymin) | (y > grid.ymax)
    if out.any():
        idx = sel[out]
        return Failure("left_domain", f"{len(idx)} particle(s) left the domain box: "
                       f"{_describe(st, idx)}", t, step, _where(st, idx))
    failed = (iv[STATUS, sel] & RETURN_MAPPING_FAILED) != 0
    if failed.any():
        idx = sel[failed]
        return Failure("return_mapping", f"Johnson–Cook return did not converge at {len(idx)} "
                       f"particle(s): {_describe(st, idx)}", t, step, _where(st, idx))
    ratio = s[RHO, sel] / st.mat[iv[MAT, sel], MAT_RHO0]
    lo, hi = limits.density_ratio
    crushed = (ratio < lo) | (ratio > hi)
    if crushed.any():
        idx = sel[crushed]
        return Failure("density", f"ρ/ρ0 outside [{lo}, {hi}] (from {ratio.min():.3g} to "
                       f"{ratio.max():.3g}) at {len(idx)} particle(s): {_describe(st, idx)}",
                       t, step, _where(st, idx))
    deep = st.cont[DEPTH, sel] > limits.max_penetration_fraction * dx
    if deep.any():
        idx = sel[deep]
        return Failure("tool_penetration", f"{len(idx)} particle(s) deeper than "
                       f"{limits.max_penetration_fraction} dx inside the tool (deepest "
                       f"{st.cont[DEPTH, sel].max() / dx:.3g} dx), escaping through it: "
                       f"{_describe(st, idx)}", t, step, _where(st, idx))
    near = _paired(st, sel, dx, limits)
    if limits.spacing_fatal and near.any():
        idx = sel[near]
        dmin = st.aux[MINDIST, sel].min()
        return Failure("spacing_collapse", f"particles closer than {limits.min_spacing_fraction}"
                       f" dx (nearest {dmin / dx:.3g} dx) at {len(idx)} particle(s), the "
                       f"signature of tensile instability: {_describe(st, idx)}",
                       t, step, _where(st, idx))
    apart = _separation(st, sel, dx, limits, bonds, t, step)
    if apart is not None:
        return apart
    margin = limits.books_margin if limits.booked else limits.energy_growth
    if energy_budget > 0 and energy > (1.0 + margin) * energy_budget:
        what = "booked energy" if limits.booked else "mechanical energy"
        return Failure("energy_growth", f"{what} {energy:.4g} J/m exceeds the "
                       f"{energy_budget:.4g} J/m put in by more than {100 * margin:.0f} %",
                       t, step)
    return None


def _separation(st, sel, dx, limits, bonds, t, step):
    """The separation failure of one case (engine.separation), or None."""
    if bonds is not None and limits.max_unborne_strain is not None:
        idx, strain = unborne_strain(st, sel, bonds)
        torn = strain > limits.max_unborne_strain
        if torn.any():
            idx = idx[torn][np.argsort(-strain[torn])]
            return Failure("separation", f"the body is coming apart: the stress carries "
                           f"{strain.max():.3g} less strain than the particles' neighbourhood "
                           f"shows (limit {limits.max_unborne_strain}) at {len(idx)} particle(s), "
                           f"worst {_describe(st, idx)}", t, step, _where(st, idx))
    if limits.max_detached_particles is not None:
        sizes, body, label = pieces(st, sel, dx)
        if len(sizes) > 1 and sizes[1] > limits.max_detached_particles:
            idx = body[label == 1]
            return Failure("separation", f"a piece of {sizes[1]} particles has split off (more "
                           f"than {limits.max_detached_particles}; {len(sizes)} pieces): "
                           f"{_describe(st, idx)}", t, step, _where(st, idx))
    return None


def _paired(st, sel, dx, limits):
    """Mask of the moving particles of sel with a neighbour closer than min_spacing × dx."""
    moving = (st.iv[FLAGS, sel] & FIXED_VELOCITY) == 0
    return (st.aux[MINDIST, sel] < limits.min_spacing_fraction * dx) & moving


def paired_particles(st, sel, dx, limits):
    """How many moving particles of sel are paired (the `paired_particles` history)."""
    return int(_paired(st, sel, dx, limits).sum())


def case_index(st, n_cases):
    """Particle indices of each case, in id order, so that a sum over a case adds its particles
    in the same order however the state is sorted in memory."""
    order = np.lexsort((st.iv[PID], st.iv[CASE]))
    counts = np.bincount(st.iv[CASE], minlength=n_cases)
    return np.split(order, np.cumsum(counts)[:-1])
