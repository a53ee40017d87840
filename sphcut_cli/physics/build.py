"""make_physics(options): the njit functions for one precision and one set of model switches.

Choices fixed per build are closure constants from a frozen, hashable options object (compiled once
per option set); values that vary per case or per material live in arrays.
"""
from dataclasses import dataclass
from functools import lru_cache
from types import SimpleNamespace

import numpy as np

from .mls_gradient import make_consistency
from .contact_laws import make_contact
from .eos import make_eos
from .heat import make_heat
from .kernel import make_kernel
from .plasticity import make_plasticity
from .stabilisers import make_stabilisers
from .stress import make_stress

PRECISIONS = {"float64": np.float64, "float32": np.float32}


@dataclass(frozen=True)
class PhysicsOptions:
    """Model switches fixed for one build."""

    precision: str = "float64"
    mechanics: bool = True
    conduction: bool = True
    plasticity: bool = True
    artificial_stress: bool = True
    gradient_correction: bool = False
    contact: bool = False          # a rigid analytic tool (cutting)
    # how the tool holds the workpiece out (physics.contact_update): "penalty", a spring
    # α_c m/dt² whose force acts in the next step (the paper's solver), or "kinematic", the
    # approach stopped within the step by an impulse; its slip "tangential", or the paper
    # solver's component-wise "reference_solver" (a reproduction switch, wrong off the axes)
    contact_method: str = "penalty"
    contact_slip: str = "tangential"
    mirror_ghosts: bool = False    # thermal ghosts that take their T from a mirror particle
    image_ghosts: bool = False     # a clamp face held by odd images of the free particles
    # the artificial stress's pair weight: Gray's f^n, or f^n less its value at the rest spacing
    shifted_artificial_stress: bool = False
    # book the artificial viscosity's dissipation and the artificial stress's work per particle
    # (two more terms in each pair, about 7 % of a step)
    energy_books: bool = True
    # the radial return's norm: "correct", or "reference_solver" (a reproduction switch, wrong in
    # shear: the paper's solver drops the factor 2 on Sxy², method.md §2)
    return_norm: str = "correct"
    # the time integration (physics.integration): "predictor_corrector", the midpoint scheme with
    # one rate evaluation a step, or "symplectic_euler": the velocity from the stress at tⁿ, then
    # the positions, density, stress and temperature from the new velocity (two evaluations)
    integrator: str = "predictor_corrector"


# the fields of a build that the pair rates read (physics.rates.make_rates_i); the return, the
# contact and the plastic update are the integration's (physics.integration)
RATES_FIELDS = ("precision", "mechanics", "conduction", "artificial_stress", "gradient_correction",
                "mirror_ghosts", "image_ghosts", "shifted_artificial_stress", "energy_books",
                "contact_method")
# the bodies that read no field of a build (the neighbour list's), and those that read only
# the precision or only the rates' fields
NO_FIELDS = ("index_by_id_i", "count_neighbours_i", "fill_neighbours_i", "mark_reference_i")
PRECISION_ONLY = ("moments_i",)
RATES_ONLY = ("rates_i", "rates_finish_i", "rates_kinematic_i", "rates_finish_kinematic_i")


def rates_build(options):
    """options with every field that the pair rates do not read at its default: builds that
    differ in those fields alone compile the rates' loops once."""
    return PhysicsOptions(**{f: getattr(options, f) for f in RATES_FIELDS})


def bodies_build(bodies, options):
    """The least build that compiles these bodies (names of make_physics's *_i functions) as
    `options` does: a loop over them is then shared by every build that agrees on it."""
    if all(b in NO_FIELDS for b in bodies):
        return PhysicsOptions()
    if all(b in PRECISION_ONLY for b in bodies):
        return PhysicsOptions(precision=options.precision)
    if all(b in RATES_ONLY for b in bodies):
        return rates_build(options)
    return options


@lru_cache(maxsize=None)
def make_scalar_physics(precision="float64", return_norm="correct", contact_slip="tangential"):
    """The scalar physics functions for one float type, return norm and contact slip, as a
    namespace."""
    F = PRECISIONS[precision]
    ns = SimpleNamespace(F=F)
    ns.kernel_value, ns.kernel_derivative, ns.kernel_pair = make_kernel(F)
    ns.pressure, ns.sound_speed = make_eos(F)
    ns.jaumann_rate, ns.deviator_norm, ns.von_mises, ns.elastic_energy_density = make_stress(F)
    (ns.homologous_temperature, ns.rate_factor, ns.flow_stress, ns.flow_stress_slope,
     ns.radial_return) = make_plasticity(F, ns.deviator_norm, return_norm)
    (ns.pair_conductivity, ns.pair_heat_flux, ns.mirror_temperature,
     ns.plastic_heating) = make_heat(F)
    (ns.pair_reciprocals, ns.artificial_viscosity, ns.artificial_stress, ns.pair_weight,
     ns.shifted_pair_weight, ns.xsph_weight) = make_stabilisers(F)
    ns.mls_gradient_rows = make_consistency(F)
    vars(ns).update(vars(make_contact(F, ns.homologous_temperature,
                                      reference_slip=contact_slip == "reference_solver")))
    return ns


@lru_cache(maxsize=None)
def make_physics(options: PhysicsOptions):
    """Scalar physics plus the per-particle bodies (moments_i, ghost_i, image_velocity_i,
    image_reaction_i, rates_i and rates_finish_i with the pair functions and their kinematic
    forms, predict_i, kick_i, correct_i, contact_i, contact_kick_i, and the neighbour list's).

    options.precision is the precision of the pair arithmetic in rates_i only; the integration,
    the return mapping and the contact (accumulated state) are float64 always.
    """
    from .gradient_moments import make_moments_i
    from .ghosts import make_ghost_i, make_image_i
    from .rates import make_rates_i
    from .stencil import count_neighbours_i, fill_neighbours_i, index_by_id_i, mark_reference_i
    from .contact_update import make_contact_i
    from .integration import make_update_i

    ns = SimpleNamespace(**vars(make_scalar_physics("float64", options.return_norm,
                                                    options.contact_slip)))
    ns.options = options
    (ns.rates_i, ns.rates_finish_i, ns.pair_constants, ns.pair_view, ns.pair_offset,
     ns.pair_increments) = make_rates_i(make_scalar_physics(options.precision), options)
    (ns.rates_kinematic_i, ns.rates_finish_kinematic_i, _, _, _,
     ns.pair_increments_kinematic) = make_rates_i(make_scalar_physics(options.precision),
                                                  options, "kinematic")
    ns.moments_i = make_moments_i(make_scalar_physics(options.precision))
    ns.ghost_i = make_ghost_i(ns)
    ns.image_velocity_i, ns.image_reaction_i = make_image_i(ns)
    ns.predict_i, ns.kick_i, ns.correct_i = make_update_i(ns, options)
    ns.contact_i, ns.contact_kick_i = make_contact_i(ns)
    (ns.count_neighbours_i, ns.fill_neighbours_i, ns.mark_reference_i,
     ns.index_by_id_i) = (count_neighbours_i, fill_neighbours_i, mark_reference_i, index_by_id_i)
    return ns
