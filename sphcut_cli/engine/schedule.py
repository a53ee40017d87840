"""A step's passes, written once: both engines run this schedule, the CPU each pass as one prange
loop, CUDA each as one kernel. A new pass is added here and nowhere else.

A pass is a loop over the particles that calls one or more per-particle bodies (physics *_i
functions) with named arrays; the bodies fused into one pass read nothing that another particle
writes in it. A primitive (sort_by_cell, neighbour_starts) is an engine's own algorithm: a sort,
a prefix sum.

One step, t → t + dt:

    predict                       y½ = yⁿ + ½dt ẏ, and the EOS, artificial stress, pair terms
    [rebuild, when due]           sort by cell, (index by id), count, starts, fill the lists
    moments                       (gradient correction)
    ghosts                        (thermal mirror ghosts)
    image_velocities              (a clamp held by images)
    rates                         the neighbour loop (a PairSum: CUDA gathers with rates_i;
                                  the CPU sums each pair once, then rates_finish)
    image_reactions               (a clamp held by images)
    correct                       yⁿ⁺¹, the return mapping, then the tool contact at t + dt

The symplectic Euler scheme (options.integrator) saves yⁿ in the predictor without advancing it,
takes the rates there, kicks the velocity (kick: vⁿ⁺¹ = vⁿ + dt a; with the kinematic contact,
contact_kick then stops the approach of a particle that would end inside the tool), takes the
kinematic rates (dr/dt, dρ/dt, dS/dt) again at the new velocity (image_velocities,
rates_kinematic) and corrects from those.

The rebuild is due on the first step and whenever a particle's predicted position has drifted
more than half the skin from where it was when the lists were built (physics.stencil).
"""
from typing import NamedTuple

# what each body takes after the particle index, by name; the engines hold arrays by these names
BODY_ARGS = {
    "predict_i": ("s", "s0", "d", "aux", "iv", "mat", "num", "dt"),
    "moments_i": ("s", "aux", "iv", "nstart", "nlist", "mat", "num"),
    "ghost_i": ("s", "aux", "iv", "where"),
    "image_velocity_i": ("s", "iv", "where"),
    "rates_i": ("s", "aux", "cont", "iv", "nstart", "nlist", "mat", "num", "d"),
    "rates_finish_i": ("acc", "s", "aux", "cont", "iv", "mat", "d"),
    "rates_kinematic_i": ("s", "aux", "cont", "iv", "nstart", "nlist", "mat", "num", "d"),
    "rates_finish_kinematic_i": ("acc", "s", "aux", "cont", "iv", "mat", "d"),
    "image_reaction_i": ("s", "d", "aux", "iv", "where"),
    "kick_i": ("s", "s0", "d", "iv", "dt"),
    "correct_i": ("s", "s0", "d", "iv", "mat", "num", "dt"),
    "contact_i": ("s", "s0", "cont", "iv", "mat", "tool", "friction", "t_end", "dt"),
    "contact_kick_i": ("s", "s0", "cont", "iv", "mat", "tool", "friction", "t_end", "dt"),
    "index_by_id_i": ("iv", "where"),
    "count_neighbours_i": ("s", "iv", "start", "grid", "r2list", "count"),
    "fill_neighbours_i": ("s", "iv", "start", "grid", "r2list", "nstart", "nlist"),
    "mark_reference_i": ("s", "xref"),
}

# the type of every name (for CUDA signatures): 2D arrays are [field, particle], C order; num,
# tool and friction are record arrays (physics.records); the scalars are the step dt and its end
# t_end = t + dt (the contact acts at the step's end); acc (the CPU's pair sums) is never a
# CUDA argument
ARG_KINDS = dict(s="f2", s0="f2", d="f2", aux="f2", cont="f2", mat="f2", xref="f2", iv="i2",
                 num="numerics", tool="tool", friction="friction", nstart="i1", nlist="i1",
                 where="i1", start="i1", grid="i1", count="i1", dt="f", t_end="f", r2list="f")

# the arrays a rebuild's sort permutes (the rest is recomputed every step or belongs to cases)
REORDERED = ("s", "s0", "d", "aux", "cont", "iv")


class Pass(NamedTuple):
    name: str
    bodies: tuple

    @property
    def args(self):
        """The union of the bodies' arguments, in order of first use."""
        out = []
        for b in self.bodies:
            out += [a for a in BODY_ARGS[b] if a not in out]
        return tuple(out)


class Primitive(NamedTuple):
    name: str


class PairSum(NamedTuple):
    """A neighbour loop. Its pair terms are the shared physics (physics.rates); how they are
    summed is each engine's own: CUDA runs gather(terms) (a thread per particle over its whole
    list, every pair evaluated from both sides, no thread writing another's rates); the CPU
    evaluates each pair once and adds it to both particles (engine.pair_sums), then runs
    finish(terms). terms: "all", or "kinematic" (physics.rates.make_rates_i)."""
    name: str
    terms: str = "all"


GATHER = Pass("rates", ("rates_i",))
FINISH = Pass("rates_finish", ("rates_finish_i",))
KINEMATIC_GATHER = Pass("rates_kinematic", ("rates_kinematic_i",))
KINEMATIC_FINISH = Pass("rates_finish_kinematic", ("rates_finish_kinematic_i",))


def gather(terms):
    """The gather pass of a PairSum's terms."""
    return KINEMATIC_GATHER if terms == "kinematic" else GATHER


def finish(terms):
    """The CPU's pass that takes a PairSum's sums into rates."""
    return KINEMATIC_FINISH if terms == "kinematic" else FINISH


def rebuild_schedule(options):
    """The neighbour-list rebuild: sort, where-index (ghosts and the CPU's pair sums find a
    particle by id), count, starts, fill."""
    steps = [Primitive("sort_by_cell"), Pass("index_by_id", ("index_by_id_i",))]
    steps += [Pass("count_neighbours", ("count_neighbours_i",)), Primitive("neighbour_starts"),
              Pass("fill_neighbours", ("fill_neighbours_i", "mark_reference_i"))]
    return tuple(steps)


def step_schedule(options):
    """The passes of one step; Primitive("rebuild") marks where a due rebuild runs."""
    steps = [Pass("predict", ("predict_i",)), Primitive("rebuild")]
    if options.gradient_correction:
        steps.append(Pass("moments", ("moments_i",)))
    if options.mirror_ghosts:
        steps.append(Pass("ghosts", ("ghost_i",)))
    if options.image_ghosts:
        steps.append(Pass("image_velocities", ("image_velocity_i",)))
    steps.append(PairSum("rates"))
    if options.image_ghosts:
        steps.append(Pass("image_reactions", ("image_reaction_i",)))
    if options.integrator == "symplectic_euler" and options.mechanics:   # else nothing to kick
        steps.append(Pass("kick", ("kick_i",)))
        if options.contact and options.contact_method == "kinematic":
            steps.append(Pass("contact_kick", ("contact_kick_i",)))
        if options.image_ghosts:   # the images follow their partners' new velocities
            steps.append(Pass("image_velocities", ("image_velocity_i",)))
        steps.append(PairSum("rates_kinematic", "kinematic"))
    steps.append(Pass("correct", ("correct_i", "contact_i") if options.contact else
                      ("correct_i",)))
    return tuple(steps)


def all_passes(options, kind):
    """Every Pass the engine of this kind ("cpu" or "cuda") compiles for these options, by
    name (the CPU can run the gather too: the reference its pair sums are tested against)."""
    steps = step_schedule(options)
    terms = [p.terms for p in steps if isinstance(p, PairSum)]
    pair = tuple(gather(t) for t in terms) + (
        tuple(finish(t) for t in terms) if kind == "cpu" else ())
    return {p.name: p for p in steps + rebuild_schedule(options) + pair
            if isinstance(p, Pass)}


def loop_source(p, kind):
    """Python source of the loop of pass p: kind "cpu" (a prange loop) or "cuda" (a kernel).
    Generated, so that a pass's arguments are named once, in BODY_ARGS."""
    head = f"def {p.name}({', '.join(p.args)}):\n"
    if kind == "cpu":
        lines = ["    for i in prange(iv.shape[1]):"]
    else:
        lines = ["    i = cuda.grid(1)", "    if i < iv.shape[1]:"]
    lines += [f"        {b}(i, {', '.join(BODY_ARGS[b])})" for b in p.bodies]
    return head + "\n".join(lines) + "\n"


def build_loop(p, kind, bodies, namespace):
    """The plain Python function of pass p (see loop_source), its bodies taken from `bodies`
    (an object with the *_i functions as attributes); namespace supplies prange or cuda."""
    assert "iv" in p.args, p   # the loop's length
    # a module name: a loop loaded from the disk cache (engine.compile_cache) rebuilds its
    # environment from the module that defines it
    scope = dict(namespace, __name__=__name__)
    scope.update({b: getattr(bodies, b) for b in p.bodies})
    exec(compile(loop_source(p, kind), f"<sphcut pass {p.name}>", "exec"), scope)
    return scope[p.name]
