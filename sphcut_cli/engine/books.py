"""The energy and heat books of one case at an output row, from the host state: what the energy
check balances and the histories record [J per m of depth]."""
from ..physics.layout import M, MAT, MAT_CP, QHELD, T, VX, VY, WAS, WCON, WPL, WRET, WVISC


def kinetic_energy(st, sel):
    """½ Σ m v² of particles sel."""
    s = st.s
    return float(0.5 * (s[M, sel] * (s[VX, sel] ** 2 + s[VY, sel] ** 2)).sum())


def elastic_energy(derived, sel):
    """Σ of the particles' elastic energies (engine.derived's third row)."""
    return float(derived[2, sel].sum())


def heat_content(st, sel):
    """Σ m c_p T of particles sel (its change is the heat taken in)."""
    return float((st.s[M, sel] * st.mat[st.iv[MAT, sel], MAT_CP] * st.s[T, sel]).sum())


def plastic_work(st, sel):
    """Σ of the plastic work done on particles sel."""
    return float(st.s[WPL, sel].sum())


def heat_to_boundary(st, sel):
    """Σ of the heat taken by held (fixed-temperature) particles of sel."""
    return float(st.s[QHELD, sel].sum())


def viscous_work(st, sel):
    """Σ of the artificial viscosity's dissipation booked by particles sel."""
    return float(st.s[WVISC, sel].sum())


def artificial_stress_work(st, sel):
    """Σ of the work the artificial stress did on particles sel (its pairs' shares)."""
    return float(st.s[WAS, sel].sum())


def return_work(st, sel):
    """Σ of the elastic energy the radial return removed at particles sel beyond their plastic
    work (the discrete return's dissipation)."""
    return float(st.s[WRET, sel].sum())


def contact_work(st, sel):
    """Σ of the work the tool's contact took from the tool's motion at particles sel: the
    friction's dissipation and the energy its penalty and friction springs hold."""
    return float(st.cont[WCON, sel].sum())


def booked_energy(st, sel, mechanical):
    """mechanical (kinetic + elastic) + plastic + the return's + contact + viscous energy less
    the artificial stress's work: what the work put in from outside has become (method §5)."""
    return (mechanical + plastic_work(st, sel) + return_work(st, sel) + contact_work(st, sel)
            + viscous_work(st, sel) - artificial_stress_work(st, sel))
