"""Case files (TOML) and the material data files they reference.

A case's ``[[material]]`` entry either gives its parameters inline or names a data file with
``file = "data/explosives/tnt.toml"``. The solver looks for that path next to the case file,
then in the repository root, then in ``<root>/data``; ``resolve_data_file`` does the same.
"""
from __future__ import annotations

import copy
import json
import math
import tomllib
from pathlib import Path

_HERE = Path(__file__).resolve()


def repo_root():
    """The blastsph repository root (the directory holding tools/)."""
    return _HERE.parents[2]


def load_toml(path):
    with Path(path).open("rb") as fh:
        return tomllib.load(fh)


def load_case(path):
    """Parse a case file; returns the TOML dict."""
    return load_toml(path)


def resolve_data_file(rel, case_path=None):
    """Locate a data file named in a case, the way the solver does."""
    p = Path(rel)
    if p.is_absolute():
        if p.exists():
            return p
        raise FileNotFoundError(rel)
    bases = []
    if case_path is not None:
        bases.append(Path(case_path).resolve().parent)
    bases += [repo_root(), repo_root() / "data"]
    for b in bases:
        if (b / p).exists():
            return (b / p).resolve()
    raise FileNotFoundError(f"data file '{rel}' not found next to the case or in {repo_root()}")


def material_table(case, case_path=None, name=None):
    """The parameters of a case material (first one if name is None), data file merged in.

    Keys given inline in the case's [[material]] entry override those of the data file.
    """
    mats = case.get("material", [])
    if not mats:
        raise KeyError("case has no [[material]]")
    if name is None:
        m = mats[0]
    else:
        found = [m for m in mats if m.get("name") == name]
        if not found:
            raise KeyError(f"no material named {name!r}")
        m = found[0]
    out = {}
    if "file" in m:
        path = resolve_data_file(m["file"], case_path)
        out.update(load_toml(path))
        out["_file"] = str(path)
    out.update({k: v for k, v in m.items() if k != "file"})
    return out


def jwl_params(case, case_path=None, name=None):
    """JWL parameters of a case material as a dict (rho0, A, B, R1, R2, omega, E0, D_cj, P_cj)."""
    mats = case.get("material", [])
    if name is None:  # first JWL material
        for m in mats:
            t = material_table(case, case_path, m.get("name"))
            if t.get("type") == "jwl":
                return t
        raise KeyError("case has no JWL material")
    t = material_table(case, case_path, name)
    if t.get("type") != "jwl":
        raise KeyError(f"material {name!r} is not JWL")
    return t


# --------------------------------------------------------------------------------------------
# Minimal TOML writer (tomllib only reads). Enough for case files: tables, arrays of tables,
# nested tables (written inline), arrays, strings, numbers, booleans.

def _value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # JSON string escapes are valid TOML basic-string escapes
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _key(k):
    k = str(k)
    if k and all(c.isalnum() or c in "_-" for c in k):
        return k
    return json.dumps(k)


def _is_table_array(v):
    return isinstance(v, list) and v and all(isinstance(x, dict) for x in v)


def dump_toml(doc, header=None):
    """Serialise a dict (as returned by tomllib) to TOML text."""
    lines = []
    if header:
        lines += ["# " + h for h in header.splitlines()]
    top = {k: v for k, v in doc.items() if not isinstance(v, dict) and not _is_table_array(v)}
    for k, v in top.items():
        lines.append(f"{_key(k)} = {_value(v)}")
    for k, v in doc.items():
        if isinstance(v, dict):
            lines += ["", f"[{_key(k)}]"] + [f"{_key(a)} = {_value(b)}" for a, b in v.items()]
        elif _is_table_array(v):
            for item in v:
                lines += ["", f"[[{_key(k)}]]"] + [f"{_key(a)} = {_value(b)}" for a, b in item.items()]
    return "\n".join(lines) + "\n"


def write_case(case, path, case_path=None, header=None):
    """Write a (modified) case dict to path.

    Relative material data-file paths are made absolute (resolved against the original case's
    directory / the repository), so the copy works from any directory.
    """
    doc = copy.deepcopy(case)
    for m in doc.get("material", []):
        if "file" in m:
            m["file"] = str(resolve_data_file(m["file"], case_path))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dump_toml(doc, header=header))
    return path
