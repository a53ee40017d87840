"""docs/case-keys.md names every key a case file may hold (the pydantic models), and no key
that none of them has."""
import re
import typing
from pathlib import Path

from pydantic import BaseModel

from sphcut_cli.case import load, models

DOC = Path(__file__).resolve().parents[2] / "docs" / "case-keys.md"


def leaf_keys(model, prefix=""):
    for name, field in model.model_fields.items():
        args = typing.get_args(field.annotation) or (field.annotation,)
        sub = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)
               and a is not models.Range]
        if sub:
            yield from leaf_keys(sub[0], f"{prefix}{name}.")
        else:
            yield prefix + name


def test_every_case_key_is_in_the_reference_and_every_listed_key_exists():
    keys = {k for cls in set(load.SCENES.values()) for k in leaf_keys(cls)}
    text = DOC.read_text()
    body = text.split("## Every case", 1)[1]
    listed = set(re.findall(r"`([a-z_][a-z0-9_]*(?:\.[A-Za-z0-9_]+)*)`", body))
    assert not keys - listed, sorted(keys - listed)
    dotted = {k for k in listed if "." in k or k in ("name", "scene")}
    assert not dotted - keys, sorted(dotted - keys)
