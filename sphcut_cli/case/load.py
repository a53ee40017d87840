"""Load a case file (TOML or YAML, one schema), apply --set overrides, validate.

Every problem becomes a CaseError whose text is one line naming the file and the key path.
"""
import difflib
import tomllib
from pathlib import Path

import tomli_w
import yaml
from pydantic import BaseModel, ValidationError

from .models import CutCase
from .validation_scenes import HeatCase, PlateCase, RingsCase

SCENES = {"orthogonal_cut": CutCase, "oscillating_plate": PlateCase, "rings": RingsCase,
          "heat_step": HeatCase, "heat_contact": HeatCase}


class CaseError(Exception):
    """Bad input: str(err) is one line, `file: key.path: what is wrong`."""

    def __init__(self, source, key, message):
        self.source, self.key, self.message = str(source), key, message
        text = f"{self.source}: {key + ': ' if key else ''}{message}"
        super().__init__(_one_line(text))


def _one_line(text):
    """Control characters (a newline in a key, say) written as escapes: one line, always."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def read_document(path):
    """Parse a TOML or YAML file into a dict (YAML with the safe loader: data only)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseError(path, "", "no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise CaseError(path, "", f"cannot read: {e.__class__.__name__}: {e}") from None
    suffix = path.suffix.lower()
    if suffix == ".toml":
        try:
            doc = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise CaseError(path, "", f"malformed TOML: {e}") from None
    elif suffix in (".yaml", ".yml"):
        try:
            doc = yaml.safe_load(text)
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
            problem = getattr(e, "problem", None) or str(e).splitlines()[0]
            raise CaseError(path, "", f"malformed YAML{where}: {problem}") from None
    else:
        raise CaseError(path, "", f"unknown case file type '{suffix}' (use .toml or .yaml)")
    if not isinstance(doc, dict):
        raise CaseError(path, "", "a case file must be a table of keys")
    return doc


def parse_override(text):
    """'a.b.c=value' → (['a','b','c'], value); the value is read as a TOML value, else a string."""
    if "=" not in text:
        raise CaseError("--set", text, "expected key.path=value")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key or any(not part for part in key.split(".")):
        raise CaseError("--set", text, "expected key.path=value")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return key.split("."), value


def apply_overrides(doc, overrides):
    for text in overrides or ():
        path, value = parse_override(text)
        node = doc
        for part in path[:-1]:
            nxt = node.get(part)
            if nxt is None:
                nxt = node[part] = {}
            if not isinstance(nxt, dict):
                raise CaseError("--set", ".".join(path), f"'{part}' is not a table")
            node = nxt
        node[path[-1]] = value
    return doc


def _fields_at(model, loc):
    """Field names of the model reached by following loc (for did-you-mean)."""
    for part in loc:
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return []
        field = model.model_fields.get(part)
        if field is None:
            return []
        ann = field.annotation
        candidates = [a for a in getattr(ann, "__args__", ()) + (ann,)
                      if isinstance(a, type) and issubclass(a, BaseModel)]
        model = candidates[0] if candidates else None
    if isinstance(model, type) and issubclass(model, BaseModel):
        return list(model.model_fields)
    return []


def _format_error(model, err):
    loc = [str(p) for p in err["loc"] if not str(p).startswith(("list[", "Range", "function-"))]
    kind, ctx, value = err["type"], err.get("ctx", {}), err.get("input")
    msg = err["msg"]
    if kind == "extra_forbidden":
        close = difflib.get_close_matches(loc[-1], _fields_at(model, loc[:-1]), n=1)
        msg = "unknown key" + (f" (did you mean '{close[0]}'?)" if close else "")
    elif kind == "missing":
        msg = "required key is missing"
    elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        op = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<",
              "less_than_equal": "<="}[kind]
        bound = next(iter(ctx.values()))
        msg = f"must be {op} {bound}, got {value!r}"
    elif kind == "value_error":
        text = str(ctx.get("error", msg))
        head, sep, rest = text.partition(": ")
        if sep and " " not in head:
            loc = loc + head.split(".")
            msg = rest
        else:
            msg = text
    elif kind == "too_short":
        msg = "must not be empty"
    elif kind == "literal_error":
        msg = f"must be one of {ctx.get('expected')}, got {value!r}"
    elif kind.endswith("_type") or kind.endswith("_parsing"):
        msg = f"{msg.lower()}, got {type(value).__name__} {value!r}"
    return ".".join(loc), msg


def validate(doc, source="<case>"):
    scene = doc.get("scene")
    if not isinstance(scene, str) or scene not in SCENES:
        key = "scene"
        if scene is None:
            raise CaseError(source, key, f"required key is missing (one of {sorted(SCENES)})")
        raise CaseError(source, key, f"unknown scene {scene!r} (one of {sorted(SCENES)})")
    model = SCENES[scene]
    try:
        return model.model_validate(doc)
    except ValidationError as e:
        errors = e.errors()
        # union members produce one error each; report the most specific (longest path)
        err = max(errors, key=lambda er: (er["type"] != "value_error" or True, len(er["loc"])))
        key, msg = _format_error(model, err)
        more = f" (and {len(errors) - 1} more problem(s))" if len(errors) > 1 else ""
        raise CaseError(source, key, msg + more) from None


def load_case(path, overrides=()):
    """Read, override and validate a case file; raises CaseError with a one-line message."""
    doc = read_document(path)
    apply_overrides(doc, overrides)
    return validate(doc, source=path)


def case_to_toml(case):
    """The resolved case as TOML text (stored in every result file)."""
    return tomli_w.dumps(case.model_dump(mode="json", exclude_none=True))


# sections that do not change what a run computes: a corrected measurement or a grown grid keeps
# the results already simulated
NOT_SIMULATED = ("experiment", "experiments", "sweep")


def simulated_toml(case):
    """The part of the resolved case that determines a run's results, as TOML (hashed as
    case_hash: results, checkpoints and sweeps resume on it)."""
    return tomli_w.dumps(case.model_dump(mode="json", exclude_none=True,
                                         exclude=set(NOT_SIMULATED)))
