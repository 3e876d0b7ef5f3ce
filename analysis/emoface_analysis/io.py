"""Reading and validating emoface results documents.

Inputs are results documents (``schemas/results.schema.json``, one per participant session),
folders of them, or the server's admin export (``schemas/results-export.schema.json``). Every
document is validated against the repository's schemas (JSON Schema draft 2020-12) before use;
the schemas are read from the repo's ``schemas/`` folder, which is the single source of truth
shared with the TypeScript side.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable

from jsonschema import Draft202012Validator, FormatChecker
from referencing import Registry, Resource
from referencing.jsonschema import DRAFT202012

__all__ = [
    "InputError",
    "ResultsDocument",
    "schema_dir",
    "default_protocol_path",
    "load_default_protocol",
    "validate_document",
    "load_inputs",
]

RESULTS_VERSION = "emoface-results/1"
EXPORT_VERSION = "emoface-results-export/1"


class InputError(ValueError):
    """A results file that cannot be used: names the file and the JSON path of the bad field."""

    def __init__(self, file: str | os.PathLike[str], path: str, message: str):
        self.file = str(file)
        self.path = path
        self.message = message
        super().__init__(f"{self.file}: {path}: {message}")


@dataclass(frozen=True)
class ResultsDocument:
    """One validated participant session.

    Attributes
    ----------
    source : str
        Where it came from: a file path, or ``file#/results/3`` for an export entry.
    data : dict
        The document as parsed JSON.
    """

    source: str
    data: dict[str, Any]


def _repo_root() -> Path:
    # analysis/emoface_analysis/io.py -> repo root is two folders above the package.
    return Path(__file__).resolve().parents[2]


def schema_dir() -> Path:
    """The folder holding the shared JSON Schemas.

    ``$EMOFACE_SCHEMAS`` overrides it; the default is the repository's ``schemas/``.
    """
    env = os.environ.get("EMOFACE_SCHEMAS")
    d = Path(env) if env else _repo_root() / "schemas"
    if not (d / "results.schema.json").is_file():
        raise FileNotFoundError(
            f"results.schema.json not found in {d}; run from an emoface checkout or set EMOFACE_SCHEMAS"
        )
    return d


def default_protocol_path() -> Path:
    """The paper's protocol, ``src/study/protocols/broekens2010.json``."""
    return _repo_root() / "src" / "study" / "protocols" / "broekens2010.json"


def load_default_protocol() -> dict[str, Any]:
    """The paper's protocol as a dict (without its ``$schema`` key)."""
    p = json.loads(default_protocol_path().read_text(encoding="utf-8"))
    p.pop("$schema", None)
    return p


@lru_cache(maxsize=4)
def _validators(directory: str) -> dict[str, Draft202012Validator]:
    d = Path(directory)
    resources = []
    schemas = {}
    for name in ("protocol.schema.json", "results.schema.json", "results-export.schema.json"):
        schema = json.loads((d / name).read_text(encoding="utf-8"))
        schemas[name] = schema
        res = Resource.from_contents(schema, default_specification=DRAFT202012)
        # Register under the $id and under the bare file name, so relative $refs resolve.
        resources.append((schema["$id"], res))
        resources.append((name, res))
    registry = Registry().with_resources(resources)
    fc = FormatChecker()
    return {name: Draft202012Validator(s, registry=registry, format_checker=fc) for name, s in schemas.items()}


def _json_path(parts: Iterable[Any]) -> str:
    out = "$"
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else f".{p}"
    return out


def _raise_first_error(validator: Draft202012Validator, doc: Any, file: str, prefix: list[Any]) -> None:
    errors = sorted(validator.iter_errors(doc), key=lambda e: (len(e.absolute_path), list(map(str, e.absolute_path))))
    if not errors:
        return
    # The deepest error is usually the most specific; report it and count the rest.
    err = max(errors, key=lambda e: len(e.absolute_path))
    more = f" (and {len(errors) - 1} more error(s))" if len(errors) > 1 else ""
    raise InputError(file, _json_path(prefix + list(err.absolute_path)), err.message + more)


def _check_consistency(doc: dict[str, Any], file: str, prefix: list[Any]) -> None:
    """Cross-field checks the schema cannot express: trials refer to the protocol's ids."""
    proto = doc["protocol"]
    cond_ids = {c["id"] for c in proto["conditions"]}
    exprs = set(proto["expressions"])
    labels = {lab["id"] for lab in proto["labels"]}
    points = proto["scale"]["points"]
    npoints = proto["naturalness"]["points"]
    for i, t in enumerate(doc["trials"]):
        base = prefix + ["trials", i]
        if t["conditionId"] not in cond_ids:
            raise InputError(
                file,
                _json_path(base + ["conditionId"]),
                f"{t['conditionId']} is not a condition of protocol {proto['id']!r} (allowed: {sorted(cond_ids)})",
            )
        if t["expression"] not in exprs:
            raise InputError(
                file,
                _json_path(base + ["expression"]),
                f"{t['expression']!r} is not an expression of protocol {proto['id']!r} (allowed: {sorted(exprs)})",
            )
        if t["practice"]:
            continue
        missing = labels - set(t["ratings"])
        if missing:
            raise InputError(file, _json_path(base + ["ratings"]), f"missing ratings for labels {sorted(missing)}")
        for lab, v in t["ratings"].items():
            if lab not in labels:
                raise InputError(
                    file, _json_path(base + ["ratings", lab]), f"unknown label {lab!r} (allowed: {sorted(labels)})"
                )
            if v > points:
                raise InputError(file, _json_path(base + ["ratings", lab]), f"{v} is above the scale's {points} points")
        if t["naturalness"] > npoints:
            raise InputError(
                file, _json_path(base + ["naturalness"]), f"{t['naturalness']} is above the scale's {npoints} points"
            )


def validate_document(doc: Any, file: str | os.PathLike[str] = "<document>") -> ResultsDocument | list[ResultsDocument]:
    """Validate one parsed JSON document: a results document or an export.

    Parameters
    ----------
    doc : Any
        Parsed JSON.
    file : str
        Name used in error messages.

    Returns
    -------
    ResultsDocument or list of ResultsDocument
        One document, or every document of an export.

    Raises
    ------
    InputError
        Naming ``file`` and the JSON path of the first bad field.
    """
    file = str(file)
    v = _validators(str(schema_dir()))
    if not isinstance(doc, dict):
        raise InputError(file, "$", f"expected a JSON object, got {type(doc).__name__}")
    version = doc.get("schemaVersion")
    if version == EXPORT_VERSION:
        _raise_first_error(v["results-export.schema.json"], doc, file, [])
        out = []
        for i, d in enumerate(doc["results"]):
            _check_consistency(d, file, ["results", i])
            out.append(ResultsDocument(f"{file}#/results/{i}", d))
        return out
    if version != RESULTS_VERSION:
        raise InputError(
            file,
            "$.schemaVersion",
            f"{version!r} is neither {RESULTS_VERSION!r} (one session) nor {EXPORT_VERSION!r} (server export)",
        )
    _raise_first_error(v["results.schema.json"], doc, file, [])
    _check_consistency(doc, file, [])
    return ResultsDocument(file, doc)


def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise InputError(path, "$", f"not valid JSON: {e.msg} at line {e.lineno} column {e.colno}") from e


def load_inputs(inputs: Iterable[str | os.PathLike[str]], progress=None) -> list[ResultsDocument]:
    """Read results files, folders of them (``*.json``, recursively) and server exports.

    Parameters
    ----------
    inputs : iterable of path
        Files or folders.
    progress : callable, optional
        Called with a message per file read.

    Returns
    -------
    list of ResultsDocument
        In input order (folders sorted by path).

    Raises
    ------
    InputError
        For the first bad document, naming the file and the field. Also when no document is found
        or a session id occurs twice.
    """
    files: list[Path] = []
    for inp in inputs:
        p = Path(inp)
        if p.is_dir():
            found = sorted(q for q in p.rglob("*.json") if q.is_file())
            if not found:
                raise InputError(p, "$", "folder holds no .json files")
            files.extend(found)
        elif p.is_file():
            files.append(p)
        else:
            raise InputError(p, "$", "no such file or folder")
    docs: list[ResultsDocument] = []
    for f in files:
        r = validate_document(_read_json(f), f)
        got = r if isinstance(r, list) else [r]
        if progress:
            progress(f"read {f} ({len(got)} session{'s' if len(got) != 1 else ''})")
        docs.extend(got)
    if not docs:
        raise InputError(", ".join(map(str, inputs)) or "<no inputs>", "$", "no results documents found")
    seen: dict[str, str] = {}
    for d in docs:
        sid = d.data["session"]["id"]
        if sid in seen:
            raise InputError(d.source, "$.session.id", f"session {sid!r} already read from {seen[sid]}")
        seen[sid] = d.source
    return docs
