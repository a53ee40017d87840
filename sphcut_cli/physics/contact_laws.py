"""Rigid analytic tool: signed distance and outward normal of a rounded wedge, the kinematic
contact's impulses (the normal approach stopped, Coulomb's return on the tangential impulse), the
penalty contact and elastic–plastic Coulomb friction, μ(T) (docs/method.md §3). The cutting scene
wires these into the engine; here they are pure functions.

Tool frame: the sharp corner (tip) at the origin, the tool moving along +x. The rake face rises
from the tip with outward normal n_r = (cos γ, sin γ); the flank runs back and up at the clearance
angle with outward normal n_f = (−sin α, −cos α). The edge arc of radius r is tangent to both.
"""
import math
from types import SimpleNamespace

from numba import njit

from .records import TOOL, record


def tool_geometry(rake_deg, clearance_deg, edge_radius):
    """The rounded wedge's fields of the tool record (records.TOOL), tip at the origin (host, SI):
    the faces' outward normals and directions away from the tip, the edge arc's centre, r."""
    g, a = math.radians(rake_deg), math.radians(clearance_deg)
    nr = (math.cos(g), math.sin(g))
    nf = (-math.sin(a), -math.cos(a))
    det = nr[0] * nf[1] - nr[1] * nf[0]  # centre C: C·n_r = −r, C·n_f = −r
    return dict(rake_nx=nr[0], rake_ny=nr[1], flank_nx=nf[0], flank_ny=nf[1],
                rake_tx=-math.sin(g), rake_ty=math.cos(g),
                flank_tx=-math.cos(a), flank_ty=math.sin(a),
                arc_x=(-edge_radius * nf[1] + edge_radius * nr[1]) / det,
                arc_y=(-edge_radius * nr[0] + edge_radius * nf[0]) / det,
                edge_radius=edge_radius)


def tool_record(rake_deg, clearance_deg, edge_radius, **motion_and_contact):
    """The tool record (records.TOOL) of a rounded wedge; motion_and_contact names the other
    fields (tip_x0, tip_y0, speed, contact_stiffness, heat_fraction, heat_to_tool_fraction)."""
    return record(TOOL, **tool_geometry(rake_deg, clearance_deg, edge_radius),
                  **motion_and_contact)


def lowest_point_offset(tool):
    """y of the tool's lowest point relative to the tip: the arc bottom (clearance ≥ 0) [m];
    tool: a tool record array (records.TOOL)."""
    return float(tool[0]["arc_y"] - tool[0]["edge_radius"])


def make_contact(F, homologous_temperature, reference_slip=False):
    zero, one = F(0.0), F(1.0)

    @njit(inline="always", cache=True)
    def tool_gap(px, py, tool):
        """method.md §3: signed gap g (< 0 inside) and outward normal of the rounded wedge [m].

        px, py: point relative to the tool tip [m]; tool: one tool record (records.TOOL).
        """
        r = tool.edge_radius
        qx, qy = px - tool.arc_x, py - tool.arc_y
        dr = qx * tool.rake_nx + qy * tool.rake_ny
        df = qx * tool.flank_nx + qy * tool.flank_ny
        if dr <= zero and df <= zero:           # inside the offset wedge
            if dr >= df:
                return dr - r, tool.rake_nx, tool.rake_ny
            return df - r, tool.flank_nx, tool.flank_ny
        if dr > zero and qx * tool.rake_tx + qy * tool.rake_ty >= zero:
            return dr - r, tool.rake_nx, tool.rake_ny
        if df > zero and qx * tool.flank_tx + qy * tool.flank_ty >= zero:
            return df - r, tool.flank_nx, tool.flank_ny
        d = math.sqrt(qx * qx + qy * qy)        # nearest to the arc (or the sharp corner)
        return d - r, qx / d, qy / d

    @njit(inline="always", cache=True)
    def friction_coefficient(T, mu0, q, T_ref, T_melt):
        """Eq. (2): temperature-dependent Coulomb coefficient μ(T) = μ0 [1 − θ^q] [-].

        T, T_ref, T_melt [K]; mu0, q [-]. θ clamped to [0, 1], so 0 ≤ μ ≤ mu0.
        """
        return mu0 * (one - homologous_temperature(T, T_ref, T_melt) ** q)

    @njit(inline="always", cache=True)
    def penalty_force(gap, nx, ny, m, dt, alpha_c):
        """method.md §3: normal penalty force f_N = −α_c m g_N n/dt² on a slave particle [N/m].

        gap [m] (< 0 penetrating), n outward tool normal, m [kg/m], dt [s], alpha_c [-].
        """
        if gap >= zero:
            return zero, zero
        k = -alpha_c * m * gap / (dt * dt)
        return k * nx, k * ny

    @njit(inline="always", cache=True)
    def tangential_slip(vx, vy, nx, ny):
        """method.md §3: the tangential part of the relative velocity, v_t = v − (v·n)n [m/s]."""
        vn = vx * nx + vy * ny
        return vx - vn * nx, vy - vn * ny

    @njit(inline="always", cache=True)
    def reference_solver_slip(vx, vy, nx, ny):
        """method.md §3: the reference solver's slip v − v∘n, a component-wise product (its bug,
        right only where n is a coordinate axis; reproduction only) [m/s]."""
        return vx - vx * nx, vy - vy * ny

    slip_of = reference_solver_slip if reference_slip else tangential_slip

    @njit(inline="always", cache=True)
    def approach_stop(vn):
        """method.md §3: the kinematic contact's normal velocity change, Δv_n = max(−v_n, 0): a
        particle approaching the rigid tool (v_n < 0) stops, one leaving it is let go [m/s]."""
        return -vn if vn < zero else zero

    @njit(inline="always", cache=True)
    def friction_impulse(vtx, vty, jn, mu, m):
        """method.md §3: Coulomb's return on the tangential impulse, j_t = −m v_t while
        m|v_t| ≤ μ j_n (stick), else −μ j_n v_t/|v_t| (slip) [N s/m].

        v_t tangential relative velocity [m/s]; jn ≥ 0 the step's normal impulse [N s/m]; mu [-];
        m [kg/m]. Returns (j_tx, j_ty).
        """
        vt = math.sqrt(vtx * vtx + vty * vty)
        limit = mu * jn
        if m * vt <= limit:
            return -m * vtx, -m * vty
        k = limit / vt
        return -k * vtx, -k * vty

    @njit(inline="always", cache=True)
    def friction_force(ftx, fty, vx, vy, nx, ny, fn, mu, m, dt, alpha_c):
        """method.md §3: elastic–plastic Coulomb friction, trial f* = f_old − α_c m v_t/dt [N/m].

        f_old (ftx, fty) [N/m] projected on the current tangent; v relative velocity [m/s]; n the
        outward normal; fn = |f_N| [N/m]; mu [-]. v_t = v − (v·n)n (or the reference solver's
        slip, a build's reproduction switch). Returns (f_tx, f_ty, slipping).
        """
        fo = ftx * nx + fty * ny
        ftx, fty = ftx - fo * nx, fty - fo * ny
        vtx, vty = slip_of(vx, vy, nx, ny)
        k = alpha_c * m / dt
        sx, sy = ftx - k * vtx, fty - k * vty
        s = math.sqrt(sx * sx + sy * sy)
        limit = mu * fn
        if s > limit:
            return limit * sx / s, limit * sy / s, True
        return sx, sy, False

    @njit(inline="always", cache=True)
    def rests_ahead(x, tip_x, moving_ahead):
        """method.md §3: whether workpiece at x rests, lying at least moving_ahead ahead of the
        tool's tip at tip_x [m] (x a number or an array)."""
        return x - tip_x >= moving_ahead

    return SimpleNamespace(tool_gap=tool_gap, friction_coefficient=friction_coefficient,
                           penalty_force=penalty_force, friction_force=friction_force,
                           rests_ahead=rests_ahead, tangential_slip=tangential_slip,
                           approach_stop=approach_stop, friction_impulse=friction_impulse)
