"""What each bench suite runs: case files and overrides, nothing else.

quick: a few minutes on 2 cores (the quick cut and short validation runs); full: the paper's case
at growing resolution (hours on a CPU; minutes on a GPU); tiny: seconds, for the test suite.
"""
from dataclasses import dataclass, field

PAPER, QUICK_CUT = "ti6al4v.toml", "ti6al4v-quick.toml"
PLATE, HEAT = "validation/plate.toml", "validation/heat_step.toml"


@dataclass(frozen=True)
class Run:
    group: str          # plate | heat | cut
    label: str
    case_file: str      # relative to cases/
    overrides: tuple = ()
    setting: dict = field(default_factory=dict, hash=False)


@dataclass
class Suite:
    speed_rows: list            # particles_over_height of the paper case, for speed vs size
    speed_seconds: float
    accuracy: list              # Runs; the first cut run is the reference of the others
    stability: list             # Runs


def _cut(label, cut_len, rows, *extra, **setting):
    over = (f"workpiece.particles_over_height={rows}", f"cut.length_mm={cut_len}",
            "output.snapshots=1", *extra)
    return Run("cut", label, QUICK_CUT, over, dict(rows=rows, **setting))


REFERENCE_NORM = 'numerics.return_norm="reference_solver"'
SYMPLECTIC = 'numerics.integrator="symplectic_euler"'
# the symplectic Euler scheme on the cut: a step 2.03 times the predictor–corrector's, under
# the 17-row cut's measured limit (1.45–1.6), the contact's spring kept (α_c × 2.03²)
SYMPLECTIC_CUT = (SYMPLECTIC, "numerics.cfl=1.3", "numerics.contact_stiffness=0.411")


def _accuracy(plate_n, plate_end, heat_dx, cut_len, cut_rows, ref_rows, wp_len,
              reference_norm_rows=()):
    # the plate case's kernel-gradient correction against the classic scheme (Gray 2001)
    runs = [Run("plate", f"plate n={n}{label}", PLATE,
                (f"plate.particles_over_thickness={n}", f"plate.end_time_s={plate_end}", *extra),
                dict(particles_over_thickness=n, gradient_correction=not extra))
            for n in plate_n
            for label, extra in (("", ()), (" classic", ("numerics.gradient_correction=false",)))]
    runs += [Run("plate", f"plate n={n} symplectic Euler", PLATE,
                 (f"plate.particles_over_thickness={n}", f"plate.end_time_s={plate_end}",
                  SYMPLECTIC), dict(particles_over_thickness=n, gradient_correction=True,
                                    integrator="symplectic_euler"))
             for n in plate_n]
    runs += [Run("heat", f"heat dx={dx * 1e6:g}um", HEAT, (f"heat.spacing_m={dx}",),
                 dict(spacing_m=dx)) for dx in heat_dx]
    wp = f"workpiece.length_mm={wp_len}"
    mid = cut_rows[-1]
    runs.append(_cut(f"cut rows={ref_rows} (reference)", cut_len, ref_rows, wp))
    runs += [_cut(f"cut rows={r}", cut_len, r, wp) for r in cut_rows]
    # the paper's solver's return (a reproduction switch): its forces against resolution too
    runs += [_cut(f"cut rows={r} reference norm", cut_len, r, wp, REFERENCE_NORM,
                  return_norm="reference_solver") for r in reference_norm_rows]
    runs += [
        _cut(f"cut rows={mid} fp32", cut_len, mid, wp, 'numerics.precision="float32"',
             precision="float32"),
        _cut(f"cut rows={mid} symplectic Euler", cut_len, mid, wp, *SYMPLECTIC_CUT,
             integrator="symplectic_euler"),
        _cut(f"cut rows={mid} mass x10", cut_len, mid, wp, "numerics.mass_scaling=10",
             mass_scaling=10),
        _cut(f"cut rows={mid} mass x100", cut_len, mid, wp, "numerics.mass_scaling=100",
             mass_scaling=100),
        _cut(f"cut rows={mid} adiabatic", cut_len, mid, wp, "numerics.heat_conduction=false",
             "tool.thermal=false", thermal="adiabatic"),
        _cut(f"cut rows={mid} adiabatic tool", cut_len, mid, wp, "tool.thermal=false",
             thermal="adiabatic tool"),
    ]
    return runs


# one factor at a time around the defaults (CFL 0.64, artificial stress on, α = 1, h/dx 1.5 for
# the cut, 1.3 for the plate; the plate in its classic form, without the gradient correction)
FACTORS = [("numerics.cfl", v) for v in (0.4, 1.0, 1.5)] + \
          [("numerics.artificial_stress.epsilon", 0.0)] + \
          [("numerics.artificial_viscosity.alpha", v) for v in (0.0, 0.5)] + \
          [("numerics.h_over_dx", v) for v in (1.2, 2.0)]


def _stability(plate_end, cut_len, cut_rows, wp_len):
    runs = []
    for scene, file, base in (
            ("plate", PLATE, ("plate.tip_speed_fraction=0.05", f"plate.end_time_s={plate_end}",
                              "numerics.gradient_correction=false")),
            ("cut", QUICK_CUT, (f"workpiece.particles_over_height={cut_rows}",
                                f"cut.length_mm={cut_len}", f"workpiece.length_mm={wp_len}",
                                "output.snapshots=1"))):
        runs.append(Run(scene, f"{scene} default", file, base, dict(setting="default")))
        for key, value in FACTORS:
            runs.append(Run(scene, f"{scene} {key.split('.')[-1]}={value}", file,
                            base + (f"{key}={value}",), dict(setting=key, value=value)))
    return runs


def _materials(nus, moduli_GPa, densities):
    """The validation plate in other materials (its corrected gradient, default cfl): over a
    period and a bit at each (ν, E, ρ); the stability map gives each its period error."""
    from ..scenes.plate import thin_plate_period
    runs = []
    for nu in nus:
        for E in moduli_GPa:
            for rho in densities:
                end = 1.15 * thin_plate_period(0.2, 0.02, E * 1e9, nu, rho)
                runs.append(Run("plate", f"plate nu={nu:g} E={E:g}GPa rho={rho:g}", PLATE,
                                (f"plate.material.poisson_ratio={nu}",
                                 f"plate.material.youngs_modulus_GPa={E}",
                                 f"plate.material.density_kg_m3={rho}",
                                 f"plate.end_time_s={end:.6g}", "output.snapshots=1"),
                                dict(setting="material", nu=nu, E_GPa=E, density=rho)))
    return runs


NUS = (0.0, 0.1, 0.2, 0.3, 0.3975, 0.45, 0.49)

SUITES = {
    # seconds in a process whose kernels are compiled already: one run of each kind
    "tiny": Suite(speed_rows=[13], speed_seconds=0.05,
                  accuracy=[r for r in _accuracy([6], 0.25, [20e-6], 0.02, [13], 17, 0.7)
                            if "fp32" not in r.label and "adiabatic" not in r.label
                            and "x100" not in r.label and "tool" not in r.label
                            and "symplectic" not in r.label],
                  stability=[r for r in _stability(0.01, 0.02, 13, 0.7)
                             if r.group == "plate" and r.label in ("plate default",
                                                                   "plate cfl=1.0")]),
    "quick": Suite(speed_rows=[13, 17, 25, 33], speed_seconds=1.0,
                   accuracy=_accuracy([6, 8, 10], 0.32, [20e-6, 10e-6], 0.2, [13, 17, 21],
                                      29, 1.0, [13, 17, 21, 29]),
                   stability=_stability(0.2, 0.1, 13, 0.7)
                   + _materials((0.0, 0.3, 0.49), (0.002,), (1000.0,))),
    # the cut of the quick case (1.5 mm workpiece, 0.8 mm of cut) at 17–41 rows, both returns:
    # the steady forces' convergence, extrapolated (bench.convergence)
    "full": Suite(speed_rows=[21, 31, 41, 61], speed_seconds=3.0,
                  accuracy=_accuracy([6, 8, 10, 14, 20], 0.32, [20e-6, 10e-6, 5e-6], 0.8,
                                     [17, 21, 29], 41, 1.5, [17, 21, 29, 41]),
                  stability=_stability(0.2, 0.3, 17, 1.5)
                  + _materials(NUS, (0.002, 0.2), (10.0, 1000.0))),
}
