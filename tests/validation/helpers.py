"""Run a case file with overrides into a temporary directory and read the result back."""
from sphcut_cli.case.load import load_case
from sphcut_cli.results.h5 import read_result
from sphcut_cli.simulate import run_case
from tests.conftest import CASES


def run(tmp_path, name, *overrides):
    case = load_case(CASES / "validation" / f"{name}.toml", list(overrides))
    (res,) = run_case(case, tmp_path)
    attrs, history, snaps = read_result(res.path)
    return case, res, history, snaps
