"""Pydantic models of a case file. Key names carry units; properties give SI values (converted once).

One schema for TOML and YAML. Every section forbids unknown keys.
"""
import math
import os
import warnings
from typing import Annotated, Literal, Optional, Union

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..errors import CaseWarning


class Section(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
Fraction = Annotated[float, Field(ge=0, le=1)]

TOOL_EXTENT_OVER_HEIGHT = 1.5   # the thermal tool's default extent, × the workpiece's height


class JohnsonCook(Section):
    A_MPa: Positive
    B_MPa: NonNegative
    C: NonNegative
    m: Positive
    n: Positive
    reference_strain_rate_per_s: Positive = 1.0


class ElasticMaterial(Section):
    density_kg_m3: Positive
    youngs_modulus_GPa: Positive
    poisson_ratio: Annotated[float, Field(gt=-1, lt=0.5)]


class WorkpieceMaterial(ElasticMaterial):
    conductivity_W_per_mK: NonNegative
    specific_heat_J_per_kgK: Positive
    reference_temperature_K: Positive = 300.0
    melting_temperature_K: Positive
    plastic_heat_fraction: Fraction = 0.9
    johnson_cook: JohnsonCook

    @model_validator(mode="after")
    def _melt_above_reference(self):
        if self.melting_temperature_K <= self.reference_temperature_K:
            raise ValueError(f"melting_temperature_K: must be > reference_temperature_K "
                             f"({self.reference_temperature_K}), got {self.melting_temperature_K}")
        return self


class ThermalMaterial(Section):
    density_kg_m3: Positive
    conductivity_W_per_mK: NonNegative
    specific_heat_J_per_kgK: Positive


class Workpiece(Section):
    length_mm: Positive
    height_mm: Positive
    particles_over_height: Annotated[int, Field(ge=2)]
    material: WorkpieceMaterial
    # the workpiece moves up to this far ahead of the tool's tip; beyond, it rests, as its fixed
    # end does, until the tool comes within it; unset: all of it moves
    moving_ahead_mm: Optional[Positive] = None


class Tool(Section):
    rake_angle_deg: Annotated[float, Field(gt=-45, lt=45)]
    clearance_angle_deg: Annotated[float, Field(ge=0, lt=45)]
    edge_radius_mm: NonNegative
    thermal: bool = False
    # the thermal tool's particles fill this far back and up from its edge; unset:
    # TOOL_EXTENT_OVER_HEIGHT × workpiece.height_mm
    thermal_extent_mm: Optional[Positive] = None
    density_kg_m3: Positive = 15250.0
    conductivity_W_per_mK: NonNegative = 88.0
    specific_heat_J_per_kgK: Positive = 292.0


class Cut(Section):
    speed_m_per_min: Positive
    depth_mm: Positive
    length_mm: Positive
    # end a cut once its forces are steady (identify.steady.steady_enough: a steady window of at
    # least steady_window_mm whose halves' means agree, and whose mean's standard error is,
    # within steady_tolerance of it); unset: on in `sweep`, off in `run`
    stop_when_steady: Optional[bool] = None
    steady_window_mm: Positive = 0.25
    steady_tolerance: Annotated[float, Field(gt=0, lt=1)] = 0.05
    # the workpiece is counted in pieces (particles within 1.5 dx linked); a piece split off
    # from it with more particles than this stops the cut (single particles do spall at the edge)
    max_detached_particles: Annotated[int, Field(ge=0)] = 10


class Friction(Section):
    law: Literal["temperature", "coulomb"] = "temperature"
    mu0: NonNegative = 0.81
    q: Positive = 5.03
    mu: NonNegative = 0.35
    heat_fraction: Fraction = 1.0
    heat_to_tool_fraction: Fraction = 0.0


class Range(Section):
    start: float
    stop: float
    num: Annotated[int, Field(ge=1)]

    def values(self):
        if self.num == 1:
            return [self.start]
        step = (self.stop - self.start) / (self.num - 1)
        return [self.start + k * step for k in range(self.num)]


GridAxis = Union[Annotated[list[float], Field(min_length=1)], Range]


class Sweep(Section):
    mu0: GridAxis = [0.1, 0.43, 0.77, 1.1, 1.43]
    q: GridAxis = [0.5, 2.0, 3.5, 5.0, 6.5]

    def axis(self, name):
        v = getattr(self, name)
        return v.values() if isinstance(v, Range) else list(v)

    @model_validator(mode="after")
    def _grid_values(self):
        for name, low, strict in (("mu0", 0.0, False), ("q", 0.0, True)):
            vals = self.axis(name)
            bad = [v for v in vals if (v <= low if strict else v < low)]
            if bad:
                op = ">" if strict else ">="
                raise ValueError(f"{name}: grid values must be {op} {low}, got {bad[0]}")
            if len(set(vals)) != len(vals):
                raise ValueError(f"{name}: grid values must be distinct")
        return self


class Experiment(Section):
    Fc_N_per_mm: Positive
    Ft_N_per_mm: Positive
    # standard uncertainty of the measured forces, for the weighted fit (added in quadrature to
    # the simulated forces' own scatter)
    Fc_uncertainty_N_per_mm: NonNegative = 0.0
    Ft_uncertainty_N_per_mm: NonNegative = 0.0
    # start of the steady window for the simulated forces; unset: detected (the later of 30 % of
    # the simulated time and the time the cutting force reaches 80 % of its late mean)
    steady_start_us: Optional[NonNegative] = None


class ArtificialViscosity(Section):
    alpha: NonNegative = 1.0
    beta: NonNegative = 1.0


class ArtificialStress(Section):
    epsilon: NonNegative = 0.3
    exponent: Positive = 4.0
    # "gray": the pair weight f^n, f = W(r)/W(dx); "shifted": max(f^n − 1, 0), which no pair at
    # or beyond the rest spacing feels (no softening of a smooth tension; it needs a larger ε)
    weight: Literal["gray", "shifted"] = "gray"


# the default ω_max dt of each integrator and gradient form (by gradient_correction), under the
# stable limits measured on the plate (docs/method.md §6): the predictor–corrector 0.58–0.67 with
# the corrected gradient for ν = 0 … 0.49, 0.69–0.74 with the kernel's for ν = 0 … 0.3; the
# symplectic Euler scheme 1.7–1.8 (corrected) and 1.1–1.3 (kernel) at ν = 0.3975 … 0.49, higher
# below
CFL_DEFAULT = {("predictor_corrector", False): 0.64, ("predictor_corrector", True): 0.5,
               ("symplectic_euler", False): 1.0, ("symplectic_euler", True): 1.5}


class Numerics(Section):
    @model_validator(mode="before")
    @classmethod
    def _cfl_of_the_gradient(cls, data):
        if isinstance(data, dict) and data.get("cfl") is None:
            form = (data.get("integrator", "predictor_corrector"),
                    bool(data.get("gradient_correction", False)))
            if form in CFL_DEFAULT:   # else the integrator's own error is reported
                data = dict(data, cfl=CFL_DEFAULT[form])
        return data

    engine: Literal["auto", "cpu", "cuda"] = "auto"
    precision: Literal["float64", "float32"] = "float64"
    h_over_dx: Annotated[float, Field(ge=1.0, le=2.5)] = 1.5
    # the time integration: "predictor_corrector" (one rate evaluation a step) or
    # "symplectic_euler" (two, the velocity first: stable to a larger cfl; docs/method.md §6)
    integrator: Literal["predictor_corrector", "symplectic_euler"] = "predictor_corrector"
    # ω_max dt, the step against the fastest mode of the discrete operator (scenes.time_step);
    # unset: CFL_DEFAULT of the integrator and the gradient's form
    cfl: Annotated[float, Field(gt=0, le=3.0)] = None
    xsph: Annotated[float, Field(ge=0, le=1)] = 0.15
    # inertia ×f for a √f larger time step (cutting only: ρ·f in the momentum equation and the
    # sound speed, c_p/f so that ρc_p, the heat and the thermal time step stay physical)
    mass_scaling: Annotated[float, Field(ge=1, le=10_000)] = 1.0
    # how the rigid tool holds the workpiece out (docs/method.md §3): "penalty", the paper
    # solver's spring α_c m |g|/dt² (contact_stiffness), or "kinematic", each step the approach
    # of a particle that would end inside is stopped by an impulse (no parameter; with the
    # symplectic Euler integrator)
    contact: Literal["penalty", "kinematic"] = "penalty"
    contact_stiffness: Annotated[float, Field(gt=0, le=1)] = 0.1
    # the slip friction opposes: "tangential", v − (v·n)n, or the paper solver's component-wise
    # v − v∘n ("reference_solver", penalty only: a reproduction switch, wrong off the axes)
    contact_slip: Literal["tangential", "reference_solver"] = "tangential"
    artificial_viscosity: ArtificialViscosity = ArtificialViscosity()
    artificial_stress: ArtificialStress = ArtificialStress()
    heat_conduction: bool = True
    # the artificial viscosity's dissipation and the artificial stress's work in the energy
    # books (histories viscous_work, artificial_stress_work); false saves about 7 % of a step
    energy_books: bool = True
    # with the books kept, a run stops once the booked energy exceeds the initial energy and the
    # work put in by this fraction (they close to 0.3 % or better in every run measured)
    books_margin: Annotated[float, Field(gt=0, le=1)] = 0.05
    # an elastic body (plate, ring) stops as come apart where the strain of a particle's
    # neighbourhood exceeds what its stress carries by this much (engine.separation)
    max_unborne_strain: Annotated[float, Field(gt=0)] = 0.15
    gradient_correction: bool = False
    return_rtol: Annotated[float, Field(gt=0, lt=1e-2)] = 1e-10
    return_max_iterations: Annotated[int, Field(ge=1, le=1000)] = 50
    # "reference_solver" reproduces the paper's solver, which returns onto a norm without the
    # factor 2 on Sxy² (σ_vm = √2 σ_y in pure shear after the return): wrong, for reproduction only
    return_norm: Literal["correct", "reference_solver"] = "correct"
    # particles closer than 0.3 dx: stop the run (true) or count them in the `paired_particles`
    # history (false); unset: the scene's default (false for cutting, true elsewhere)
    stop_on_pairing: Optional[bool] = None
    # the neighbour lists' skin, in lattice spacings: lists hold the pairs within 2h + skin and are
    # rebuilt when a particle has moved half the skin since (0: rebuilt every step)
    neighbour_skin_over_dx: Annotated[float, Field(ge=0, le=2.0)] = 0.2

    @model_validator(mode="after")
    def _contact_of_the_scheme(self):
        if self.contact_slip == "reference_solver" and self.contact != "penalty":
            raise ValueError("contact_slip: \"reference_solver\" reproduces the paper "
                             "solver's penalty friction; it needs numerics.contact = \"penalty\"")
        if self.contact == "kinematic" and self.integrator != "symplectic_euler":
            # measured: the quick cut blows up 0.05–0.2 mm in at any step (docs/method.md §3)
            raise ValueError("contact: \"kinematic\" needs numerics.integrator = "
                             "\"symplectic_euler\" (the predictor–corrector takes its stress "
                             "from a velocity the contact has not yet stopped, and goes unstable)")
        return self


# host memory a particle takes: state, rates, aux and contact arrays, the CPU engine's sort
# buffers and the fields of the two output rows kept for a failure (~1.3 kB), rounded up
BYTES_PER_PARTICLE = 1600


def machine_memory_bytes():
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def refuse_if_too_big(n_particles, key, value):
    """A case whose particles would not fit in this machine's memory is refused up front."""
    need, have = n_particles * BYTES_PER_PARTICLE, machine_memory_bytes()
    if need > have:
        raise ValueError(f"{key}: {value} makes about {n_particles:.3g} particles, which would "
                         f"need {need / 1e9:.3g} GB; this machine has {have / 1e9:.3g} GB")


class MeasuredCut(Experiment):
    """One measured test of [[experiments]]: its own cutting conditions, which replace the case's
    cut.speed_m_per_min, cut.depth_mm and tool.edge_radius_mm, and its forces."""
    name: Annotated[str, Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.+-]+$")]
    speed_m_per_min: Positive
    depth_mm: Positive
    edge_radius_mm: NonNegative
    # true: `sweep` runs the grid at its conditions and `fit` fits to it; false: predicted only
    fit: bool = True


def _first_message(err):
    """The message of a validation error without pydantic's framing."""
    errors = getattr(err, "errors", None)
    if callable(errors):
        e = errors()[0]
        where = ".".join(str(x) for x in e["loc"])
        return f"{where + ': ' if where else ''}{e['msg'].removeprefix('Value error, ')}"
    return str(err)


class Output(Section):
    history_rows: Annotated[int, Field(ge=1, le=1_000_000)] = 200
    snapshots: Annotated[int, Field(ge=0, le=10_000)] = 5


class CaseBase(Section):
    name: Annotated[str, Field(min_length=1, max_length=200, pattern=r"^[A-Za-z0-9_.+-]+$")]
    numerics: Numerics = Numerics()
    output: Output = Output()

    @model_validator(mode="after")
    def _mass_scaling_only_where_quasi_static(self):
        # the validation scenes measure dynamics (a period, a bounce) that inertia changes
        if self.numerics.mass_scaling != 1.0 and getattr(self, "scene", "") != "orthogonal_cut":
            raise ValueError(f"numerics.mass_scaling: must be 1 for scene {self.scene!r} (its "
                             f"answer is dynamic), got {self.numerics.mass_scaling}")
        return self


class CutCase(CaseBase):
    scene: Literal["orthogonal_cut"]
    workpiece: Workpiece
    tool: Tool
    cut: Cut
    friction: Friction = Friction()
    sweep: Sweep = Sweep()
    experiment: Optional[Experiment] = None
    experiments: list[MeasuredCut] = []

    @model_validator(mode="after")
    def _geometry(self):
        wp, cut = self.workpiece, self.cut
        if cut.depth_mm >= wp.height_mm:
            raise ValueError(f"cut.depth_mm: must be < workpiece.height_mm ({wp.height_mm}), "
                             f"got {cut.depth_mm}")
        if self.tool.thermal and self.friction.heat_to_tool_fraction > 0:
            # the share would leave the books without warming a tool particle
            raise ValueError("friction.heat_to_tool_fraction: must be 0 with tool.thermal = true "
                             "(the thermal tool takes its heat by conduction across the "
                             "interface; a share deposited into tool particles is not modelled)")
        if self.numerics.gradient_correction:
            # measured: the quick cut blows up at the tool's first contact (the energy check
            # stops it at 3.86 µs, h = 1.5 and 1.3 dx alike); the correction is the plate's
            raise ValueError("numerics.gradient_correction: not supported with the tool's "
                             "contact (the corrected scheme goes unstable at first contact)")
        if cut.length_mm > (wp.length_mm - 2 * wp.height_mm) * (1 + 1e-9):   # round-off in mm
            raise ValueError(f"cut.length_mm: must leave twice the height uncut before the fixed "
                             f"far end (≤ {wp.length_mm - 2 * wp.height_mm:g}), got "
                             f"{cut.length_mm}")
        if wp.moving_ahead_mm is not None and wp.moving_ahead_mm < 2 * wp.height_mm * (1 - 1e-9):
            raise ValueError(f"workpiece.moving_ahead_mm: must be at least twice the height, "
                             f"as much as the cut must leave before the fixed end "
                             f"(≥ {2 * wp.height_mm:g}), got {wp.moving_ahead_mm}")
        dx = wp.height_mm / (wp.particles_over_height - 1)
        across = cut.depth_mm / dx
        if across < 4 - 1e-9:
            raise ValueError(f"workpiece.particles_over_height: needs ≥ 4 particles across the "
                             f"depth of cut, got {across:.2f} (raise it to "
                             f"{math.ceil(4 * wp.height_mm / cut.depth_mm) + 1})")
        refuse_if_too_big(self.particles(), "workpiece.particles_over_height",
                          wp.particles_over_height)
        if self.tool.edge_radius_mm < 0.25 * dx:
            warnings.warn(CaseWarning(
                f"tool.edge_radius_mm: {self.tool.edge_radius_mm:g} is under a quarter of the "
                f"particle spacing ({0.25 * dx:.3g} mm at {wp.particles_over_height} rows): the "
                f"particles see a sharp edge"), stacklevel=2)
        return self

    @model_validator(mode="after")
    def _experiments(self):
        names = [e.name for e in self.experiments]
        if len(set(names)) != len(names):
            twice = next(n for n in names if names.count(n) > 1)
            raise ValueError(f"experiments: names must be distinct, {twice!r} is given twice")
        if self.experiments and self.experiment is not None:
            raise ValueError("experiment: give one [experiment] (at the case's own cut) or "
                             "[[experiments]] (each at its own conditions), not both")
        for k, e in enumerate(self.experiments):
            try:
                self.for_experiment(e)
            except ValueError as err:   # the test's conditions break the geometry's limits
                raise ValueError(f"experiments[{k}] ({e.name}): {_first_message(err)}") from None
        return self

    def steady_start_s(self):
        """The [experiment]'s named start of the steady window [s], or None (detected)."""
        named = self.experiment.steady_start_us if self.experiment else None
        return None if named is None else named * 1e-6

    def for_experiment(self, e):
        """This case at the conditions of measured test e, fitted to its forces alone: named
        <case>-<test>, one [experiment], no [[experiments]]."""
        body = self.model_dump(exclude={"experiments"})
        body["name"] = f"{self.name}-{e.name}"
        body["cut"].update(speed_m_per_min=e.speed_m_per_min, depth_mm=e.depth_mm)
        body["tool"]["edge_radius_mm"] = e.edge_radius_mm
        body["experiment"] = e.model_dump(include=set(Experiment.model_fields))
        return CutCase.model_validate(body, strict=False)

    def particles(self):
        """Particles of one case: the workpiece lattice, and the tool's when it is thermal."""
        wp = self.workpiece
        dx = wp.height_mm / (wp.particles_over_height - 1)
        n = wp.particles_over_height * (wp.length_mm / dx + 1)
        # the tool's lattice fills a square of its extent: 0.6 n at the default extent
        tool_scale = self.thermal_tool_extent_mm() / (TOOL_EXTENT_OVER_HEIGHT * wp.height_mm)
        return n * (1 + 0.6 * self.tool.thermal * tool_scale ** 2)

    def thermal_tool_extent_mm(self):
        """How far back and up from the edge the thermal tool's particles reach."""
        extent = self.tool.thermal_extent_mm
        return TOOL_EXTENT_OVER_HEIGHT * self.workpiece.height_mm if extent is None else extent
