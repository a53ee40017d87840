"""Measured against predicted forces of one or more `sphcut predict` runs, as a Markdown table:
one row per test and law, the law each prediction used, fitted or not.

    python scripts/prediction_table.py results/predicted-A/prediction.json results/predicted-B/prediction.json
"""
import argparse
import json
from pathlib import Path


def rows(body):
    law = body["law"]
    name = (f"μ0 = {law['mu0']:.3g}, q = {law['q']:.3g} ({law['estimate']}; "
            f"{' + '.join(law['fitted_to'])})")
    for t in body["tests"]:
        cells = [name, t["name"], f"{t['speed_m_per_min']:g}",
                 f"{1000 * t['edge_radius_mm']:.1f}", "fitted" if t["fitted"] else "predicted"]
        for k in ("Fc", "Ft"):
            measured = f"{t[k + '_N_per_mm']:.1f} ± {t.get(k + '_uncertainty_N_per_mm', 0.0):.1f}"
            if k not in t:
                cells += [measured, t["status"], ""]
                continue
            band = f" [{t[k + '_band'][0]:.0f}–{t[k + '_band'][1]:.0f}]" if body["band"] else ""
            cells += [measured, f"{t[k]:.1f} ± {t[k + '_sem']:.1f}{band}",
                      f"{100 * t['dev_' + k]:+.1f} % ({t['pull_' + k]:+.1f}σ)"]
        yield cells


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("predictions", nargs="+", type=Path)
    a = ap.parse_args()
    head = ["law", "test", "vc (m/min)", "edge (µm)", "", "Fc measured", "Fc predicted", "δFc",
            "Ft measured", "Ft predicted", "δFt"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for path in a.predictions:
        for cells in rows(json.loads(path.read_text())):
            print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
