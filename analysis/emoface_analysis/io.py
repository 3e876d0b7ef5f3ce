"""Reading and validating emoface results documents.

Inputs are results documents (``schemas/results.schema.json``, one per participant session),
folders of them, the server's admin export (``schemas/results-export.schema.json``), or jsPsych
data with ``emoface-trial`` rows (JSON, CSV, JATOS result files; converted to results documents by
:mod:`emoface_analysis.jspsych`). Every
document is validated against the repository's schemas (JSON Schema draft 2020-12) before use,
the same files the TypeScript side generates its types and validators from; only what a schema
cannot say (trials refer to the protocol's conditions, expressions, labels and scale points) is
checked here.

The schemas are found in this order: ``$EMOFACE_SCHEMAS``; the package's own ``schemas/`` (in a
checkout a symlink to the repo's ``schemas/``, in an installed wheel a copy made at build time);
the repo's ``schemas/`` two folders above the package. The paper's protocol likewise comes from
the package's ``protocols/`` (a symlink to ``src/study/protocols/``).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Iterable

from jsonschema import Draft202012Validator, FormatChecker
from referencing import Registry, Resource
from referencing.jsonschema import DRAFT202012

from .schema_check import Unsupported, compile_schemas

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


_PACKAGE = Path(__file__).resolve().parent
SCHEMA_NAMES = ("heads.schema.json", "protocol.schema.json", "results.schema.json", "results-export.schema.json")


def _repo_root() -> Path:
    # analysis/emoface_analysis/io.py -> repo root is two folders above the package.
    return _PACKAGE.parents[1]


def _first_with(candidates: Iterable[Path], name: str) -> Path | None:
    return next((d for d in candidates if (d / name).is_file()), None)


def schema_dir() -> Path:
    """The folder holding the shared JSON Schemas.

    ``$EMOFACE_SCHEMAS`` overrides it; then the package's ``schemas/`` (shipped in the wheel; a
    symlink to the repo's ``schemas/`` in a checkout), then the repository's ``schemas/``.

    Raises
    ------
    FileNotFoundError
        Naming every folder looked in.
    """
    env = os.environ.get("EMOFACE_SCHEMAS")
    candidates = [Path(env)] if env else [_PACKAGE / "schemas", _repo_root() / "schemas"]
    d = _first_with(candidates, "results.schema.json")
    if d is None:
        raise FileNotFoundError(
            f"results.schema.json not found in {', '.join(map(str, candidates))}; "
            "reinstall emoface-analysis or set EMOFACE_SCHEMAS to an emoface checkout's schemas/ folder"
        )
    return d


def default_protocol_path() -> Path:
    """The paper's protocol, ``broekens2010.json`` (``src/study/protocols/`` in the repo)."""
    candidates = [_PACKAGE / "protocols", _repo_root() / "src" / "study" / "protocols"]
    d = _first_with(candidates, "broekens2010.json")
    if d is None:
        raise FileNotFoundError(f"broekens2010.json not found in {', '.join(map(str, candidates))}")
    return d / "broekens2010.json"


def load_default_protocol() -> dict[str, Any]:
    """The paper's protocol as a dict (without its ``$schema`` key), valid under protocol.schema.json."""
    path = default_protocol_path()
    p = _read_json(path)
    _check("protocol.schema.json", p, str(path), [])
    p.pop("$schema", None)
    return p


@lru_cache(maxsize=4)
def _schemas(directory: str) -> dict[str, dict[str, Any]]:
    d = Path(directory)
    return {name: json.loads((d / name).read_text(encoding="utf-8")) for name in SCHEMA_NAMES}


_FORMATS = FormatChecker()


@lru_cache(maxsize=4)
def _validators(directory: str) -> dict[str, Draft202012Validator]:
    schemas = _schemas(directory)
    resources = []
    for name, schema in schemas.items():
        res = Resource.from_contents(schema, default_specification=DRAFT202012)
        # Register under the $id and under the bare file name, so relative $refs resolve.
        resources.append((schema["$id"], res))
        resources.append((name, res))
    registry = Registry().with_resources(resources)
    return {name: Draft202012Validator(s, registry=registry, format_checker=_FORMATS) for name, s in schemas.items()}


@lru_cache(maxsize=4)
def _fast_checks(directory: str) -> dict[str, Callable[[Any], bool]]:
    """The schemas compiled to yes/no checks (:mod:`emoface_analysis.schema_check`); empty if unsupported."""
    try:
        return compile_schemas(_schemas(directory), _FORMATS)
    except Unsupported:
        return {}


def _check(name: str, doc: Any, file: str, prefix: list[Any]) -> None:
    """Validate ``doc`` against the schema ``name``: the compiled check first, jsonschema when it says no.

    Raises
    ------
    InputError
        jsonschema's most specific error (see :func:`_raise_first_error`).
    """
    directory = str(schema_dir())
    fast = _fast_checks(directory).get(name)
    if fast is not None and fast(doc):
        return
    _raise_first_error(_validators(directory)[name], doc, file, prefix)


def _json_path(parts: Iterable[Any]) -> str:
    out = "$"
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else f".{p}"
    return out


def _short(message: str, limit: int = 300) -> str:
    """``message`` cut in the middle when longer than ``limit`` characters (jsonschema quotes whole values)."""
    return message if len(message) <= limit else f"{message[: limit - 60]} … {message[-50:]}"


def _raise_first_error(validator: Draft202012Validator, doc: Any, file: str, prefix: list[Any]) -> None:
    """Raise an :class:`InputError` for the most specific schema error of ``doc``, if any.

    The message is jsonschema's, which quotes the bad value and what is allowed, e.g.
    ``'5' is not of type 'integer'`` or ``'oblique' is not one of ['frontal', 'lateral']``.
    """
    errors = sorted(validator.iter_errors(doc), key=lambda e: (len(e.absolute_path), list(map(str, e.absolute_path))))
    if not errors:
        return
    # The deepest error is usually the most specific; report it and count the rest.
    err = max(errors, key=lambda e: len(e.absolute_path))
    more = f" (and {len(errors) - 1} more error(s))" if len(errors) > 1 else ""
    raise InputError(file, _json_path(prefix + list(err.absolute_path)), _short(err.message) + more)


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
    if not isinstance(doc, dict):
        raise InputError(file, "$", f"expected a JSON object, got {type(doc).__name__}")
    version = doc.get("schemaVersion")
    if version == EXPORT_VERSION:
        _check("results-export.schema.json", doc, file, [])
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
    _check("results.schema.json", doc, file, [])
    _check_consistency(doc, file, [])
    return ResultsDocument(file, doc)


def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise InputError(path, "$", f"not valid JSON: {e.msg} at line {e.lineno} column {e.colno}") from e


# What a folder is searched for: results documents and exports (.json), and jsPsych data (.json,
# .csv, JATOS .txt exports and .zip/.jrzip archives; see emoface_analysis.jspsych).
INPUT_SUFFIXES = (".json", ".csv", ".txt", ".zip", ".jrzip")


def load_inputs(
    inputs: Iterable[str | os.PathLike[str]],
    progress=None,
    protocols: Iterable[str | os.PathLike[str]] = (),
) -> list[ResultsDocument]:
    """Read results files, folders of them (recursively), server exports and jsPsych data.

    Parameters
    ----------
    inputs : iterable of path
        Files or folders: emoface results documents and server exports (``.json``); jsPsych data
        with ``emoface-trial`` rows (``.json`` arrays, ``.csv``) and JATOS result files holding it
        (``.txt``, ``.zip``, ``.jrzip``).
    progress : callable, optional
        Called with a message per file read.
    protocols : iterable of path, optional
        Protocol files that jsPsych data may name (the bundled ``broekens2010`` is always known).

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
            found = sorted(q for q in p.rglob("*") if q.is_file() and q.name.lower().endswith(INPUT_SUFFIXES))
            if not found:
                raise InputError(p, "$", f"folder holds no {', '.join(INPUT_SUFFIXES)} files")
            files.extend(found)
        elif p.is_file():
            files.append(p)
        else:
            raise InputError(p, "$", "no such file or folder")
    known: dict[str, dict[str, Any]] | None = None

    def jspsych_docs(sets) -> list[ResultsDocument]:
        nonlocal known
        from .jspsych import jspsych_documents

        if known is None:
            known = {}
            default = load_default_protocol()
            known[default["id"]] = default
            for pf in protocols:
                proto = _read_json(Path(pf))
                _check("protocol.schema.json", proto, str(pf), [])
                proto.pop("$schema", None)
                known[proto["id"]] = proto
        out = []
        for src, d in jspsych_documents(sets, known, progress=progress):
            r = validate_document(d, src)
            out.extend(r if isinstance(r, list) else [r])
        return out

    docs: list[ResultsDocument] = []
    for f in files:
        if f.suffix.lower() == ".json":
            parsed = _read_json(f)
            from .jspsych import is_jspsych_rows

            if is_jspsych_rows(parsed):
                got = jspsych_docs([(str(f), parsed)])
            else:
                r = validate_document(parsed, f)
                got = r if isinstance(r, list) else [r]
        else:
            from .jspsych import read_jspsych_file

            got = jspsych_docs(read_jspsych_file(f))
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
