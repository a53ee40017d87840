"""PNG plots of a result file: force histories (Fc, Ft against the experiment) and particle fields
(plastic strain, temperature, von Mises stress) at the stored snapshot times, like the paper's
Figs. 5–7. Reads result files only; knows nothing of the engine."""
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


def field_plot(path, out, names=("eps_pl", "T"), snapshots=None):
    """One row per snapshot, one column per field: particles coloured by the field."""
    plt = _pyplot()
    attrs, _, snaps = read_result(path)
    if snapshots is None:
        snapshots = range(len(snaps))
    snapshots = [k for k in snapshots if k < len(snaps)]
    if not snapshots:
        return None
    fig, axes = plt.subplots(len(snapshots), len(names), squeeze=False, dpi=110,
                             figsize=(5.0 * len(names), 2.6 * len(snapshots)))
    # a failed run's last snapshot is the state that failed: frame what is still finite in it
    last = snaps[snapshots[-1]][1]
    ok = np.isfinite(last["x"]) & np.isfinite(last["y"])
    if not ok.any():
        last, ok = snaps[snapshots[0]][1], np.ones(len(snaps[snapshots[0]][1]["x"]), bool)
    lim = (last["x"][ok].min(), last["x"][ok].max(), last["y"][ok].min(), last["y"][ok].max())
    for row, k in enumerate(snapshots):
        t, f = snaps[k]
        for col, name in enumerate(names):
            label, unit, cmap = FIELD_LABELS[name]
            v = f[name] * (1e-6 if name == "mises" else 1.0)
            ax = axes[row, col]
            work = f["body"] == 0
            ax.scatter(f["x"][~work] * 1e3, f["y"][~work] * 1e3, s=1, c="0.75", lw=0)
            sc = ax.scatter(f["x"][work] * 1e3, f["y"][work] * 1e3, s=2, c=v[work], cmap=cmap,
                            lw=0)
            fig.colorbar(sc, ax=ax, label=f"{label} ({unit})", shrink=0.9)
            ax.set_aspect("equal")
            ax.set_xlim(lim[0] * 1e3, lim[1] * 1e3)
            ax.set_ylim(lim[2] * 1e3, lim[3] * 1e3)
            ax.set_title(f"t = {t * 1e6:.1f} µs", fontsize=9)
            ax.set_xlabel("x (mm)", fontsize=8)
            ax.set_ylabel("y (mm)", fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return out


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
