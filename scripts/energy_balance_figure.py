"""The energy books row by row: what the work put in has become, less that work, as a share of it,
for a cut and for an elastic scene — with the books sphcut keeps (the history energy_balance) and
with the books of a code that keeps fewer (a cut: the friction heat |f_t||v_t| as the contact's
book and no return term; an elastic scene: kinetic and elastic energy alone).

    python scripts/energy_balance_figure.py adiabatic-cut.h5 plate.h5 --out docs/figures/energy-balance.png

The cut of docs/figures/energy-balance.png: cases/ti6al4v-quick.toml with
numerics.heat_conduction=false, tool.thermal=false, friction.heat_to_tool_fraction=0.5,
workpiece.particles_over_height=13, workpiece.length_mm=1.0, cut.length_mm=0.3; the plate:
cases/validation/plate.toml with plate.end_time_s=0.3.
"""
import argparse
from pathlib import Path

import numpy as np

from sphcut_cli.results.h5 import read_result


def residuals(path):
    """(time [s], kept books' residual, fewer books' residual, what they are a share of, label)."""
    attrs, h, _ = read_result(path)
    t = h["time"]
    if "tool_work" in h:
        put_in = h["tool_work"]
        fewer = (h["plastic_work"] + h["friction_work"] + h["kinetic_energy"]
                 + h["internal_energy"] + h["viscous_work"] - h["artificial_stress_work"]) - put_in
        ok = put_in > 0.02 * put_in[-1]
        return (t[ok], h["energy_balance"][ok] / put_in[ok], fewer[ok] / put_in[ok],
                "of the tool's work so far", "adiabatic cut")
    mechanical = h["kinetic_energy"] + h["internal_energy"]
    e0 = mechanical[0] - h["energy_balance"][0]     # the balance starts at the initial energy
    return (t, h["energy_balance"] / e0, (mechanical - e0) / e0, "of the initial energy",
            attrs.get("case_toml", "").split('scene = "')[-1].split('"')[0].replace("_", " "))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, default=Path("energy-balance.png"))
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(a.results), figsize=(5.2 * len(a.results), 3.8), dpi=120)
    for ax, path in zip(np.atleast_1d(axes), a.results):
        t, kept, fewer, share, label = residuals(path)
        ax.plot(t * 1e3, 100 * fewer, "C3", lw=1, label="fewer books")
        ax.plot(t * 1e3, 100 * kept, "C0", lw=1.5, label="sphcut's books (energy_balance)")
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("time (ms)")
        ax.set_ylabel(f"booked − put in (% {share})")
        ax.set_title(f"{label}: kept {100 * np.abs(kept).max():.2g} %, fewer "
                     f"{100 * np.abs(fewer).max():.2g} %", fontsize=9)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out)
    print(a.out)


if __name__ == "__main__":
    main()
