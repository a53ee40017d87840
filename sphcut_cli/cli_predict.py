"""`sphcut predict`: the measured tests of a case run at an identified law.

Parse → call → print, like the other commands (cli.py)."""
import json
from pathlib import Path
from typing import List, Optional

import typer

from .cli import CHECKPOINT_HELP, SET_HELP, _exit_codes, _fail, _load, _progress, _say


def predict(case_file: Path = typer.Argument(..., help="Cutting case with [[experiments]] or an "
                                                       "[experiment]."),
            law: Path = typer.Option(..., "--law", help="A fit.json written by `sphcut fit`."),
            out: Path = typer.Option(None, "--out", help="Directory for the runs and "
                                                         "prediction.json (default "
                                                         "results/<case name>-predicted)."),
            set_: Optional[List[str]] = typer.Option(None, "--set", help=SET_HELP),
            experiment: Optional[List[str]] = typer.Option(
                None, "--experiment", help="Predict this test only (default: every test of "
                                           "the case); repeatable."),
            estimate: str = typer.Option("weighted", "--estimate",
                                         help="The fit's law: weighted (χ², its 68 % region) "
                                              "or spline (the paper's δF̂ minimum)."),
            band: bool = typer.Option(False, "--band",
                                      help="Also run the corners of the law's region: each "
                                           "test's band of forces (5 runs a test, one batch)."),
            checkpoint_every: float = typer.Option(300.0, "--checkpoint-every", min=0,
                                                   help=CHECKPOINT_HELP),
            as_json: bool = typer.Option(False, "--json", help="Print one JSON object on stdout.")):
    """Run each measured test of the case at the law of a fit and print predicted against
    measured forces (signed deviations, pulls, and with --band the region's band).

    Writes DIR/<test>/ result files, DIR/prediction.json and DIR/prediction.png. Runs already
    complete in DIR are not run again.
    """
    case = _load(case_file, set_)
    if case.scene != "orthogonal_cut":
        _fail(f"{case_file}: scene: a prediction needs scene = \"orthogonal_cut\", got "
              f"{case.scene!r}", 2)
    try:
        body = json.loads(law.read_text())
    except (OSError, json.JSONDecodeError) as e:
        _fail(f"{law}: not a readable fit.json ({e})", 2)
    from .identify.report import prediction_lines
    from .plots import prediction_plot
    from .predict import predict as run_prediction
    out = out or Path("results") / f"{case.name}-predicted"
    with _exit_codes(case_file), _progress(as_json) as progress:
        result = run_prediction(case, body, out, experiment, estimate, band, progress,
                                checkpoint_every_s=checkpoint_every or None)
    for line in prediction_lines(result):
        _say(line)
    plot = prediction_plot(result, out / "prediction.png")
    _say(f"→ {out / 'prediction.json'}, {plot}")
    if as_json:
        print(json.dumps(result))
    raise typer.Exit(1 if any("Fc" not in t for t in result["tests"]) else 0)
