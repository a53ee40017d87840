"""One chart of measured against predicted forces for one or more `sphcut predict` runs (each law
its own marker), e.g. the README's:

    python scripts/prediction_chart.py results/a/prediction.json results/b/prediction.json \
        --out docs/figures/predictions.png
"""
import argparse
import json
from pathlib import Path

from sphcut_cli.plots import prediction_plot


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("predictions", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, default=Path("predictions.png"))
    a = ap.parse_args()
    print(prediction_plot([json.loads(p.read_text()) for p in a.predictions], a.out))


if __name__ == "__main__":
    main()
