"""Mirror ghosts, each a pass of its own so that a ghost reads its mirror's predicted state while
nothing writes it (no race on a GPU):

- ghost_i: the temperature each particle shows to heat conduction (the image method);
- image_velocity_i, image_reaction_i: a clamp face held by odd images. The held particles next
  to the face move as the negated mirror images of the free ones and carry no stress, so the
  displacement vanishes on the face itself (not on the first held row, half a spacing behind
  it); the force the plate's pairs put on an image goes to its partner, which keeps the scheme
  the gradient of one strain energy (a constraint u_ghost = −u_partner, no energy made)."""
from numba import njit

from .layout import (
    DVX, DVY, FLAGS, GAX, GAY, IMAGE_GHOST, IMAGE_PARTNER, M, MIRROR, MIRROR_ODD, T, TCOND, VX,
    VY,
)


def make_ghost_i(ph):
    mirror_temperature = ph.mirror_temperature

    @njit(inline="always", cache=True)
    def ghost_i(i, s, aux, iv, where):
        """Carslaw & Jaeger 1959: aux[TCOND, i] = T of particle i, or its mirror's image [K].

        where[id] = the current index of the particle with that id (after the sort).
        """
        m = iv[MIRROR, i]
        if m < 0:
            aux[TCOND, i] = s[T, i]
        else:
            aux[TCOND, i] = mirror_temperature(s[T, i], s[T, where[m]],
                                               (iv[FLAGS, i] & MIRROR_ODD) != 0)

    return ghost_i


def make_image_i(ph):
    @njit(inline="always", cache=True)
    def image_velocity_i(i, s, iv, where):
        """Randles & Libersky 1996: a ghost's odd image, v_ghost = −v_partner [m/s] (u = 0 on
        the face between them; before the rates)."""
        if iv[FLAGS, i] & IMAGE_GHOST:
            m = where[iv[MIRROR, i]]
            s[VX, i] = -s[VX, m]
            s[VY, i] = -s[VY, m]

    @njit(inline="always", cache=True)
    def image_reaction_i(i, s, d, aux, iv, where):
        """Cook et al. 2002: the constraint u_g = −u_p as a master–slave transformation, so the
        partner's dv/dt less (m_g/m_p) a_g, the ghost's from the plate's pairs [m/s²]."""
        if iv[FLAGS, i] & IMAGE_PARTNER:
            g = where[iv[MIRROR, i]]
            ratio = s[M, g] / s[M, i]
            d[DVX, i] -= ratio * aux[GAX, g]
            d[DVY, i] -= ratio * aux[GAY, g]

    return image_velocity_i, image_reaction_i
