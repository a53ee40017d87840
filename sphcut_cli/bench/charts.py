"""PNG charts of a bench body: speed vs size, accuracy vs cost (Pareto front marked), stability,
the cut's steady forces against resolution."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GROUP_STYLE = {"plate": ("tab:blue", "o"), "heat": ("tab:orange", "s"), "cut": ("tab:green", "^")}


def speed_chart(body, path):
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for engine in sorted({r["engine"] for r in body["speed"]}):
        rs = sorted((r for r in body["speed"] if r["engine"] == engine),
                    key=lambda r: r["n_particles"])
        n = [r["n_particles"] for r in rs]
        a.loglog(n, [r["particle_steps_per_s"] for r in rs], "o-", label=engine)
        b.loglog(n, [r["wall_s_per_mm"] for r in rs], "o-", label=engine)
    pps = [r["particle_steps_per_s"] for r in body["speed"]]
    a.set_ylim(min(pps) / 3, max(pps) * 3)      # a decade or more: noise does not look like trend
    a.set(xlabel="particles", ylabel="particle-steps / s", title="throughput (bare step)")
    b.set(xlabel="particles", ylabel="wall s per mm of cut", title="cost of the cut")
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle(f"{body['machine']['cpu']} · {body['machine']['numba_threads']} threads",
                 fontsize=8)
    return _save(fig, path)


def accuracy_chart(body, path):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for group, (color, marker) in GROUP_STYLE.items():
        rs = [r for r in body["accuracy"] if r["group"] == group and math.isfinite(r["error"])
              and r["error"] > 0]
        if not rs:
            continue
        ax.loglog([r["loop_s"] for r in rs], [r["error"] for r in rs], marker, color=color,
                  label=f"{group}: {rs[0].get('error_of', '')}", alpha=0.8)
        for r in rs:
            ax.annotate(r["label"].replace(f"{group} ", ""), (r["loop_s"], r["error"]),
                        fontsize=6, xytext=(3, 3), textcoords="offset points")
        front = sorted((r for r in rs if r.get("pareto")), key=lambda r: r["loop_s"])
        ax.loglog([r["loop_s"] for r in front], [r["error"] for r in front], "-", color=color,
                  lw=1.5, alpha=0.6)
    ax.set(xlabel="time loop of the run, compilation excluded [s]", ylabel="relative error",
           title="accuracy against cost (lines: Pareto front of each group)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, path)


def stability_chart(body, path):
    rows = body["stability"]
    scenes = sorted({r["group"] for r in rows})
    labels = []
    for r in rows:
        tag = r["label"].split(" ", 1)[1]
        if tag not in labels:
            labels.append(tag)
    fig, ax = plt.subplots(figsize=(2.2 + 2.2 * len(scenes), 0.45 * len(labels) + 1.2))
    for i, tag in enumerate(labels):
        for j, scene in enumerate(scenes):
            r = next((x for x in rows if x["group"] == scene and x["label"].endswith(tag)), None)
            if r is None:
                continue
            ok = r["status"] == "complete"
            ax.add_patch(plt.Rectangle((j, i), 1, 1, color="#b7e1b0" if ok else "#f3a6a0"))
            text = "stable" if ok else r["reason"].split(":", 1)[0]
            ax.text(j + 0.5, i + 0.5, text, ha="center", va="center", fontsize=7)
    ax.set_xlim(0, len(scenes))
    ax.set_ylim(len(labels), 0)
    ax.set_xticks([j + 0.5 for j in range(len(scenes))], scenes)
    ax.set_yticks([i + 0.5 for i in range(len(labels))], labels, fontsize=7)
    ax.set_title("stability map (one factor at a time; red: stopped by that health check)",
                 fontsize=8)
    return _save(fig, path)


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def all_charts(body, out_dir):
    return [speed_chart(body, out_dir / "bench-speed.png"),
            accuracy_chart(body, out_dir / "bench-accuracy.png"),
            stability_chart(body, out_dir / "bench-stability.png"),
            forces_chart(body, out_dir / "bench-forces.png")]


NORM_STYLE = {"correct": ("tab:blue", "o", "correct return"),
              "reference_solver": ("tab:red", "s", "reference solver's return")}


def forces_chart(body, path):
    """Steady Fc and Ft against the particle spacing, per return norm, with the Richardson
    limit at dx = 0 (its uncertainty as the bar) and the measured force as a band."""
    conv = body.get("convergence") or {}
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, force in zip(axes, ("Fc", "Ft")):
        meas = conv.get("measured", {})
        if force in meas:
            m, u = meas[force], meas.get(f"{force}_uncertainty", 0.0)
            ax.axhspan(m - u, m + u, color="0.85")
            ax.axhline(m, color="k", lw=1, label=f"measured {m:g} ± {u:g}")
        for norm, entry in conv.get("norms", {}).items():
            color, marker, name = NORM_STYLE[norm]
            dx = [h * 1e6 for h in entry["dx_m"]]
            f = entry[force]
            err = [s if s is not None and math.isfinite(s) else 0.0 for s in f["scatter"]]
            ax.errorbar(dx, f["values"], yerr=err, fmt=marker + "-", color=color, capsize=3,
                        label=name)
            if f.get("asymptotic"):
                ax.errorbar([0.0], [f["extrapolated"]], yerr=[f["uncertainty"]], fmt="*",
                            color=color, ms=10, capsize=4,
                            label=f"limit {f['extrapolated']:.1f} (order {f['order']:.2f})")
        ax.set_xlim(left=-1.0)
        ax.set(xlabel="particle spacing dx [µm]", ylabel=f"{force} [N/mm]",
               title=f"steady {force} (bars: the steady window's scatter)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    return _save(fig, path)
