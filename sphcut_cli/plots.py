"""PNG plots of a result file: force histories (Fc, Ft against the experiment) and particle fields
(plastic strain, temperature, von Mises stress) at the stored snapshot times, like the paper's
Figs. 5–7, with the particles at their size and the tool's outline. Reads result files only;
knows nothing of the engine."""
from pathlib import Path

import numpy as np

from .results.h5 import read_result

FIELD_LABELS = {"eps_pl": ("equivalent plastic strain", "1", "viridis"),
                "T": ("temperature", "K", "inferno"),
                "mises": ("von Mises stress", "MPa", "plasma")}


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def force_plot(path, out, experiment=None):
    """Fc and Ft (N/mm) against time; dashed lines at the measured forces when given."""
    plt = _pyplot()
    attrs, hist, _ = read_result(path)
    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    t_us = hist["time"] * 1e6
    for name, colour in (("Fc", "C0"), ("Ft", "C1")):
        ax.plot(t_us, hist[name], colour, label=f"{name} (simulated)")
        if experiment is not None:
            ax.axhline(experiment[name], color=colour, ls="--", lw=1,
                       label=f"{name} measured {experiment[name]:g} N/mm")
    ax.set_xlabel("time (µs)")
    ax.set_ylabel("force per width (N/mm)")
    title = attrs.get("name", Path(path).stem)
    if "mu0" in attrs:
        title += f"  μ0 = {attrs['mu0']:.3g}, q = {attrs['q']:.3g}"
    ax.set_title(f"{title}  [{attrs['status']}]")
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return out


def tool_outline(attrs, t, reach):
    """x, y [m] of the rigid tool's outline at time t (None: no tool in the result): the rake
    face and the flank `reach` back from the edge, the edge arc between them (tool_* attributes,
    simulate.tool_attrs)."""
    if "tool_edge_radius" not in attrs:
        return None
    a = {k[5:]: float(v) for k, v in attrs.items() if k.startswith("tool_")}
    r, cx, cy = a["edge_radius"], a["arc_x"], a["arc_y"]
    start = np.arctan2(a["rake_ny"], a["rake_nx"])
    end = np.arctan2(a["flank_ny"], a["flank_nx"])
    if end > start:
        end -= 2.0 * np.pi
    arc = np.linspace(start, end, 48)                  # clockwise, round the cutting edge
    ax, ay = cx + r * np.cos(arc), cy + r * np.sin(arc)
    rake = (ax[0] + reach * a["rake_tx"], ay[0] + reach * a["rake_ty"])
    flank = (ax[-1] + reach * a["flank_tx"], ay[-1] + reach * a["flank_ty"])
    back = (min(rake[0], flank[0]), max(rake[1], flank[1]))  # closes the body behind the edge
    xs = np.concatenate([[back[0], rake[0]], ax, [flank[0], back[0]]])
    ys = np.concatenate([[back[1], rake[1]], ay, [flank[1], back[1]]])
    x0 = a["tip_x0"] + a["speed"] * t
    return xs + x0, ys + a["tip_y0"]


def _particles(ax, f, values, mask, dx_mm, **style):
    """Particles as discs of their own area dx² (diameter 2dx/√π, in data units), so that they
    cover the material as it is and show where it has opened."""
    from matplotlib.collections import EllipseCollection
    xy = np.column_stack([f["x"][mask], f["y"][mask]]) * 1e3
    n = len(xy)
    d = np.full(n, 2.0 * dx_mm / np.sqrt(np.pi))
    discs = EllipseCollection(d, d, np.zeros(n), units="xy",
                              offsets=xy, offset_transform=ax.transData, linewidths=0, **style)
    if values is not None:
        discs.set_array(values[mask])
    ax.add_collection(discs)
    return discs


def _panel(ax, attrs, t, f, values, shown, dx, lim, cmap, clim):
    """One field panel: the shown particles coloured, the rest grey, the tool's outline, mm
    axes framed on lim; returns the coloured collection (for a colour bar)."""
    rest = ~shown & np.isfinite(f["x"])
    if rest.any():
        _particles(ax, f, None, rest, dx * 1e3, facecolors="0.8")
    discs = _particles(ax, f, values, shown, dx * 1e3, cmap=cmap)
    if clim is not None:
        discs.set_clim(*clim)
    outline = tool_outline(attrs, t, 2.0 * (lim[3] - lim[2]))
    if outline is not None:
        ax.fill(outline[0] * 1e3, outline[1] * 1e3, facecolor="none", edgecolor="k", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlim(lim[0] * 1e3, lim[1] * 1e3)
    ax.set_ylim(lim[2] * 1e3, lim[3] * 1e3)
    ax.set_xlabel("x (mm)", fontsize=8)
    ax.set_ylabel("y (mm)", fontsize=8)
    return discs


def field_plot(path, out, names=("eps_pl", "T"), snapshots=None):
    """The paper's Figs. 6–7 for one result: one column per field (plastic strain,
    temperature), one row per snapshot; particles drawn at their size, the tool's outline."""
    plt = _pyplot()
    attrs, _, snaps = read_result(path)
    if snapshots is None:
        snapshots = range(len(snaps))
    snapshots = [k for k in snapshots if k < len(snaps)]
    if not snapshots:
        return None
    fig, axes = plt.subplots(len(snapshots), len(names), squeeze=False, dpi=130,
                             figsize=(5.2 * len(names), 2.8 * len(snapshots)))
    first = snaps[snapshots[0]][1]
    dx = float(attrs.get("dx_m", 0.0)) or _spacing(first["x"], first["y"])
    for row, k in enumerate(snapshots):
        t, f = snaps[k]
        if not (np.isfinite(f["x"]) & np.isfinite(f["y"])).any():   # a blown-up last state
            f = dict(f, x=first["x"], y=first["y"])
        lim = _frame(attrs, t, f)
        for col, name in enumerate(names):
            label, unit, cmap = FIELD_LABELS[name]
            v = f[name] * (1e-6 if name == "mises" else 1.0)
            ax = axes[row, col]
            work = (f["body"] == 0) & np.isfinite(v)
            shown = work | ((f["body"] != 0) & (name == "T"))   # the tool's heat is a field too
            clim = ((float(np.nanmin(v[shown])), _upper(name, v[shown])) if shown.any()
                    else None)
            discs = _panel(ax, attrs, t, f, v, shown, dx, lim, cmap, clim)
            fig.colorbar(discs, ax=ax, label=f"{label} ({unit})", shrink=0.9)
            ax.set_title(f"{label}, t = {t * 1e6:.1f} µs", fontsize=9)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return out


def resolution_figure(paths, out, name="eps_pl", snapshot=-1):
    """The paper's Fig. 6 (name "eps_pl") or Fig. 7 ("T"): one field of several results side by
    side (e.g. two resolutions of one cut) at the same snapshot, one shared colour scale."""
    plt = _pyplot()
    label, unit, cmap = FIELD_LABELS[name]
    runs = []
    for path in paths:
        attrs, _, snaps = read_result(path)
        t, f = snaps[snapshot]
        v = f[name] * (1e-6 if name == "mises" else 1.0)
        shown = ((f["body"] == 0) | (name == "T")) & np.isfinite(v) & np.isfinite(f["x"])
        runs.append((attrs, t, f, v, shown))
    lo = min(float(v[m].min()) for _, _, _, v, m in runs)
    hi = max(_upper(name, v[m]) for _, _, _, v, m in runs)
    fig, axes = plt.subplots(1, len(runs), squeeze=False, dpi=110,
                             figsize=(5.0 * len(runs) + 1.0, 3.4))
    for ax, path, (attrs, t, f, v, shown) in zip(axes[0], paths, runs):
        work = f["body"] == 0
        lim = _frame(attrs, t, f)
        dx = float(attrs.get("dx_m", 0.0)) or _spacing(f["x"][work & shown], f["y"][work & shown])
        discs = _panel(ax, attrs, t, f, v, shown, dx, lim, cmap, (lo, hi))
        n = int(attrs.get("n_particles", work.sum()))
        ax.set_title(f"{Path(path).stem}: {n / 1000:.3g}k particles, t = {t * 1e6:.1f} µs",
                     fontsize=9)
    fig.colorbar(discs, ax=list(axes[0]), label=f"{label} ({unit})", shrink=0.9)
    fig.savefig(out, bbox_inches="tight")
    plt.close(fig)
    return out


def _upper(name, values):
    """The colour scale's top: the largest value, or for plastic strain its 99th percentile (a
    few particles sheared along the rake face would otherwise leave the chip one colour)."""
    values = values[np.isfinite(values)]
    if not len(values):
        return 1.0
    return float(np.percentile(values, 99.0) if name == "eps_pl" else values.max())


def _frame(attrs, t, f):
    """(xmin, xmax, ymin, ymax) [m] to draw: around the tool's edge, from one workpiece height
    behind it to two ahead (the chip and the primary shear zone), or everything finite."""
    ok = np.isfinite(f["x"]) & np.isfinite(f["y"])
    x, y = f["x"][ok], f["y"][ok]
    work = f["body"][ok] == 0
    if "tool_tip_x0" not in attrs or not work.any():
        return x.min(), x.max(), y.min(), y.max()
    height = y[work].max() - y[work].min()
    edge = float(attrs["tool_tip_x0"]) + float(attrs["tool_speed"]) * t
    near = (x > edge - height) & (x < edge + 2.0 * height)
    return (max(edge - height, x.min()), min(edge + 2.0 * height, x.max()), y[near].min(),
            y[near & work].max() + 0.1 * height)


def _spacing(x, y):
    """The lattice spacing of a result written without dx_m: the median nearest distance."""
    from scipy.spatial import cKDTree
    d, _ = cKDTree(np.column_stack([x, y])).query(np.column_stack([x, y]), k=2)
    return float(np.median(d[:, 1]))


def cutting_plots(path, experiment=None):
    """The force and field PNGs beside a cutting result file; returns their paths."""
    path = Path(path)
    forces = force_plot(path, path.with_name(path.stem + "-forces.png"), experiment)
    fields = field_plot(path, path.with_name(path.stem + "-fields.png"))
    return [p for p in (forces, fields) if p is not None]



def fit_plot(body, out):
    """The spline error surface δF̂(μ0, q) with the grid samples and the optimum, and the weighted
    fit's point and the extent of its 68 % region (fit.json body)."""
    import numpy as np

    from .identify.surface import interpolant
    plt = _pyplot()
    mu0, q = np.array(body["mu0_grid"]), np.array(body["q_grid"])
    err = np.zeros((len(mu0), len(q)))
    valid = np.zeros(err.shape, bool)
    for p in body["points"]:
        i, j = divmod(p["index"], len(q))
        err[i, j], valid[i, j] = p["err_F"], True
    mq, qq = np.linspace(mu0[0], mu0[-1], 120), np.linspace(q[0], q[-1], 120)
    f = interpolant(mu0, q, err, valid)
    surf = np.array([[f(a, b) for b in qq] for a in mq])
    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=120)
    cs = ax.contourf(qq, mq, surf * 100, levels=30, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="δF̂ (%)")
    Q, MU = np.meshgrid(q, mu0)
    ax.plot(Q.ravel(), MU.ravel(), "w.", ms=6, label="simulated grid points")
    ax.plot(body["query_q"], body["query_mu0"], "wx", ms=9, mew=2,
            label=f"best of {body['query_points']}² query points")
    for x in body.get("excluded", []):
        ax.plot(x["q"], x["mu0"], "rx", ms=9, mew=2)
    if body.get("mu0_given_q"):
        v = np.array(body["mu0_given_q"])
        ax.plot(v[:, 0], v[:, 1], "w--", lw=1, label="valley: best μ0 at each q")
    if body.get("weighted_mu0") is not None:
        (m0, m1), (q0, q1) = body["weighted_mu0_interval"], body["weighted_q_interval"]
        ax.add_patch(plt.Rectangle((q0, m0), q1 - q0, m1 - m0, fill=False, ec="orange",
                                   ls=":", lw=1.2, label="weighted fit's 68 % region"))
        ax.plot(body["weighted_q"], body["weighted_mu0"], "o", mfc="none", mec="orange", ms=9,
                mew=2, label=f"weighted fit μ0 = {body['weighted_mu0']:.3g}, "
                             f"q = {body['weighted_q']:.3g} (χ² = {body['chi2_min']:.2g})")
    ax.plot(body["q"], body["mu0"], "r*", ms=14,
            label=f"optimum μ0 = {body['mu0']:.3g}, q = {body['q']:.3g} "
                  f"(δF̂ = {100 * body['err_F']:.1f} %)")
    ax.set_xlabel("q")
    ax.set_ylabel("μ0")
    ax.set_title(f"{body['case_name']}: δF̂ surface, {body['interpolation'].split(' (')[0]}",
                 fontsize=8)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return out


def fit_forces_plot(result_dir, body, out):
    """Fig. 5 of the paper: every grid point's force history (thin), the best sample's (thick)
    and, when verified, the optimum's; beside them bars of measured against simulated forces."""
    plt = _pyplot()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4), dpi=120,
                                 gridspec_kw=dict(width_ratios=[2.2, 1]))
    exp = body["experiment"]
    best = min(body["points"], key=lambda p: p["err_F"])
    verified = body.get("verify", {}).get("status") == "complete"
    runs = [(Path(result_dir) / p["file"], p is best) for p in body["points"]]
    if verified:
        runs.append((Path(body["verify"]["file"]), True))
    for path, thick in runs:
        _, hist, _ = read_result(path)
        for name, colour in (("Fc", "C0"), ("Ft", "C1")):
            ax.plot(hist["time"] * 1e6, hist[name], colour, lw=1.6 if thick else 0.4,
                    alpha=1.0 if thick else 0.35)
    for name, colour in (("Fc", "C0"), ("Ft", "C1")):
        ax.axhline(exp[f"{name}_N_per_mm"], color=colour, ls="--", lw=1, label=f"{name} measured")
    ax.set_xlabel("time (µs)")
    ax.set_ylabel("force per width (N/mm)")
    ax.set_title("force histories of the grid (thick: best sample)", fontsize=9)
    ax.legend(fontsize=8)
    labels = ["measured", f"best sample\nμ0={best['mu0']:g}, q={best['q']:g}"]
    fc = [exp["Fc_N_per_mm"], best["Fc"]]
    ft = [exp["Ft_N_per_mm"], best["Ft"]]
    if verified:
        labels.append(f"optimum\nμ0={body['mu0']:.3g}, q={body['q']:.3g}")
        fc.append(body["verify"]["Fc"])
        ft.append(body["verify"]["Ft"])
    x = range(len(labels))
    bx.bar([k - 0.2 for k in x], fc, 0.4, color="C0", label="Fc")
    bx.bar([k + 0.2 for k in x], ft, 0.4, color="C1", label="Ft")
    bx.set_xticks(list(x), labels, fontsize=7)
    bx.set_ylabel("N/mm")
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return out


def prediction_plot(bodies, out):
    """Measured against predicted Fc and Ft for every test of one or more prediction.json bodies:
    error bars of the measurement's uncertainty (x) and the run's standard error (y), the band of
    the law's region as a thin bar where run; colour: the cutting speed, marker: the law, filled:
    the tests that law was fitted to."""
    plt = _pyplot()
    bodies = bodies if isinstance(bodies, list) else [bodies]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.8), dpi=120)
    speeds = sorted({t["speed_m_per_min"] for b in bodies for t in b["tests"]})
    markers = "osD^v"
    for ax, k in zip(axes, ("Fc", "Ft")):
        values = [v for b in bodies for t in b["tests"] if k in t
                  for v in (t[k], t[f"{k}_N_per_mm"], *t.get(f"{k}_band", ()))]
        if not values:
            continue
        lo, hi = 0.9 * min(values), 1.1 * max(values)
        ax.plot([lo, hi], [lo, hi], "k-", lw=0.8, label="predicted = measured")
        ax.fill_between([lo, hi], [0.9 * lo, 0.9 * hi], [1.1 * lo, 1.1 * hi], color="0.9",
                        label="± 10 %")
        for n, body in enumerate(bodies):
            for t in (t for t in body["tests"] if k in t):
                colour = f"C{speeds.index(t['speed_m_per_min'])}"
                x, y = t[f"{k}_N_per_mm"], t[k]
                if body["band"]:
                    ax.plot([x, x], t[f"{k}_band"], color=colour, lw=4, alpha=0.3)
                ax.errorbar(x, y, xerr=t.get(f"{k}_uncertainty_N_per_mm", 0.0),
                            yerr=t[f"{k}_sem"], fmt=markers[n % len(markers)], color=colour,
                            mfc=colour if t["fitted"] else "white", ms=6, capsize=2)
                if n == 0:
                    ax.annotate(t["name"], (x, y), fontsize=6, xytext=(4, -9),
                                textcoords="offset points")
            law = body["law"]
            ax.plot([], [], markers[n % len(markers)], color="0.3",
                    label=f"μ0 = {law['mu0']:.3g}, q = {law['q']:.3g} from "
                          f"{' + '.join(law['fitted_to'])} (filled: fitted)")
        for s in speeds:
            ax.plot([], [], "s", color=f"C{speeds.index(s)}", label=f"{s:g} m/min")
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_aspect("equal")
        ax.set_xlabel(f"measured {k} (N/mm)")
        ax.set_ylabel(f"predicted {k} (N/mm)")
        ax.legend(fontsize=6, loc="upper left")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return out
