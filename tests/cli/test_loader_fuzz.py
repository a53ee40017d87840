"""The case loader treats its input as data: random and mutated TOML/YAML documents
give either a valid case or one CaseError line naming the file, never another exception; YAML
tags that would construct Python objects are refused; names cannot reach outside --out."""
import copy
import math
import tomllib

import pytest
import tomli_w
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st
from typer.testing import CliRunner

from sphcut_cli.case.load import CaseError, load_case
from sphcut_cli.case.models import CaseBase
from sphcut_cli.cli import app
from tests.conftest import CASES

QUICK = CASES / "ti6al4v-quick.toml"
BASE = tomllib.loads(QUICK.read_text())
SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])

scalars = st.one_of(st.integers(-10**12, 10**12), st.floats(allow_nan=True, allow_infinity=True),
                    st.text(max_size=20), st.booleans(), st.just(1e300), st.just(-0.0))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                        st.dictionaries(st.text(max_size=8),
                                                                        inner, max_size=3)),
                      max_leaves=8)


def _paths(doc, prefix=()):
    for k, v in doc.items():
        yield prefix + (k,)
        if isinstance(v, dict):
            yield from _paths(v, prefix + (k,))


PATHS = list(_paths(BASE))


@st.composite
def mutated(draw):
    doc = copy.deepcopy(BASE)
    for _ in range(draw(st.integers(1, 4))):
        path = draw(st.sampled_from(PATHS))
        node = doc
        for part in path[:-1]:
            node = node.get(part) if isinstance(node.get(part), dict) else None
            if node is None:
                break
        if node is None:
            continue
        action = draw(st.sampled_from(["replace", "delete", "add"]))
        if action == "replace":
            node[path[-1]] = draw(values)
        elif action == "delete":
            node.pop(path[-1], None)
        else:
            node[draw(st.text(min_size=1, max_size=10))] = draw(values)
    return doc


def _outcome(path):
    try:
        case = load_case(path)
    except CaseError as e:
        text = str(e)
        assert text.startswith(str(path)) and "\n" not in text, text
        return "refused"
    assert isinstance(case, CaseBase)
    return "valid"


@SETTINGS
@given(doc=mutated(), as_yaml=st.booleans())
def test_mutated_case_files_load_or_give_one_line(tmp_path, doc, as_yaml):
    if as_yaml:
        path = tmp_path / "case.yaml"
        path.write_text(yaml.safe_dump(doc, allow_unicode=True))
    else:
        path = tmp_path / "case.toml"
        try:
            path.write_text(tomli_w.dumps(doc))
        except (TypeError, ValueError):   # tomli-w cannot write this one (e.g. mixed arrays)
            return
    _outcome(path)


@SETTINGS
@given(text=st.one_of(st.text(max_size=300),
                      st.builds(lambda a, b: a + b, st.just(QUICK.read_text()[:400]),
                                st.text(max_size=40))),
       suffix=st.sampled_from([".toml", ".yaml", ".yml"]))
def test_random_text_loads_or_gives_one_line(tmp_path, text, suffix):
    path = tmp_path / f"case{suffix}"
    path.write_text(text, encoding="utf-8")
    _outcome(path)


@pytest.mark.parametrize("tag", ["!!python/object/apply:os.system ['echo owned']",
                                 "!!python/name:os.system", "!!binary aGVsbG8="])
def test_yaml_tags_that_build_objects_are_refused(tmp_path, tag):
    path = tmp_path / "case.yaml"
    path.write_text(f"name: {tag}\nscene: orthogonal_cut\n")
    r = CliRunner().invoke(app, ["run", str(path), "--print-case"])
    assert r.exit_code == 2 and r.output.count("\n") == 1, r.output


@pytest.mark.parametrize("name", ["../escape", "/abs/path", "a/b", "..\\x", ""])
def test_a_case_name_cannot_make_a_path_outside_out(name):
    with pytest.raises(CaseError, match=r"name"):
        load_case(QUICK, [f'name="{name}"'])


def test_non_finite_numbers_are_refused_by_key():
    for value in (math.inf, math.nan):
        with pytest.raises(CaseError, match="cut.speed_m_per_min"):
            load_case(QUICK, [f"cut.speed_m_per_min={value}"])
