"""Named records that reach the physics: the rigid tool, each case's friction law, the numerical
constants. Each is a numpy structured array (a record array of one element for the tool and the
numerics, one row per case for friction), read field by field by name in both engines (numba
compiles `tool[0].edge_radius` to one load on the CPU and on the GPU alike; numpy gives the same
attribute access, so the bodies also run as plain Python, as under the CUDA simulator). SI units.
"""
import numpy as np


def _record(fields):
    """An aligned record dtype whose elements read their fields as attributes."""
    return np.dtype((np.record, np.dtype(fields, align=True)))


# the rigid analytic tool, tip frame (physics.contact_laws): the outward normals and the
# directions away from the tip of the rake face and the flank, the edge arc's centre and radius
# [m], the tip's position at t = 0 and speed along +x, the penalty factor α_c, the share η of
# friction work turned into heat and the share of that heat sent to the tool, and how far ahead
# of the tip the workpiece moves (layout.RESTING beyond it; infinite: all of it) [m]
TOOL = _record([
    ("rake_nx", "f8"), ("rake_ny", "f8"), ("flank_nx", "f8"), ("flank_ny", "f8"),
    ("rake_tx", "f8"), ("rake_ty", "f8"), ("flank_tx", "f8"), ("flank_ty", "f8"),
    ("arc_x", "f8"), ("arc_y", "f8"), ("edge_radius", "f8"),
    ("tip_x0", "f8"), ("tip_y0", "f8"), ("speed", "f8"),
    ("contact_stiffness", "f8"), ("heat_fraction", "f8"), ("heat_to_tool_fraction", "f8"),
    ("moving_ahead", "f8"),
])

# one case's friction law: Eq. (2) μ(T) = μ0 [1 − θ^q] (law TEMPERATURE) or Eq. (1), constant μ
FRICTION = _record([("mu0", "f8"), ("q", "f8"), ("mu", "f8"), ("law", "i8")])
LAW_TEMPERATURE, LAW_COULOMB = 0, 1

# numerical constants of a scene: smoothing length and lattice spacing [m], artificial viscosity
# α, β, artificial stress ε and exponent n and the kernel at the rest spacing W(dx) [1/m²], XSPH
# ε, the return mapping's relative tolerance and iteration cap, the neighbour lists' skin [m]
NUMERICS = _record([
    ("h", "f8"), ("dx", "f8"), ("viscosity_alpha", "f8"), ("viscosity_beta", "f8"),
    ("stress_epsilon", "f8"), ("stress_exponent", "f8"), ("kernel_at_dx", "f8"),
    ("xsph", "f8"), ("return_rtol", "f8"), ("return_max_iterations", "i8"), ("skin", "f8"),
])


def record(dtype, **fields):
    """A one-element record array of dtype with the named fields set (the rest zero)."""
    out = np.zeros(1, dtype)
    unknown = set(fields) - set(dtype.names)
    if unknown:
        raise KeyError(f"no field {sorted(unknown)} in {dtype.names}")
    for k, v in fields.items():
        out[0][k] = v
    return out


def no_tool():
    """The tool record of a scene without a tool."""
    return np.zeros(1, TOOL)


def friction_laws(n_cases, mu0=0.0, q=0.0, mu=0.0, law=LAW_TEMPERATURE):
    """n_cases friction rows, all alike (a scene's default; a cut writes its grid points)."""
    out = np.zeros(n_cases, FRICTION)
    out["mu0"], out["q"], out["mu"], out["law"] = mu0, q, mu, law
    return out
