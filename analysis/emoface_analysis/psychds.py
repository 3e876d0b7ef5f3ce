"""A Psych-DS dataset from results documents: ``emoface-analysis export --psych-ds OUT``.

The same dataset as the results server's ``GET /api/admin/export.psychds.zip``
(``src/server/psychds.ts``): ``dataset_description.json`` (a schema.org Dataset whose
``variableMeasured`` describes every column) and one tidy CSV per session under ``data/``, named
with Psych-DS keywords (``data/study-broekens2010_subject-P001_data.csv``), one row per trial ×
rated label. The columns and their descriptions are the shared data dictionary
``schemas/psychds-variables.json``; cells are written as the server writes them (RFC 4180, text
that a spreadsheet would run as a formula prefixed with a single quote).
"""

from __future__ import annotations

import json
import re
import zipfile
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Iterable

from .io import InputError, ResultsDocument, schema_dir

__all__ = ["psychds_files", "write_psychds", "keyword_value", "iso_now", "columns"]


def _dictionary() -> dict[str, Any]:
    return json.loads((schema_dir() / "psychds-variables.json").read_text(encoding="utf-8"))


def columns() -> list[str]:
    """The columns of every data file, in order."""
    return [v["name"] for v in _dictionary()["variables"]]


def keyword_value(s: str) -> str:
    """A Psych-DS keyword value: letters and digits only (``[a-zA-Z0-9]+``); ``unknown`` if none."""
    return re.sub(r"[^a-zA-Z0-9]", "", s) or "unknown"


def iso_now() -> str:
    """Now in UTC as JavaScript's ``toISOString`` writes it (milliseconds, ``Z``)."""
    t = datetime.now(timezone.utc)
    return t.strftime("%Y-%m-%dT%H:%M:%S.") + f"{t.microsecond // 1000:03d}Z"


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return str(int(v)) if v.is_integer() else repr(v)
    s = str(v)
    if re.match(r"^[=+\-@\t\r]", s):
        s = "'" + s
    return '"' + s.replace('"', '""') + '"' if re.search(r'[",\r\n]', s) else s


def _rows(d: dict[str, Any]) -> list[list[Any]]:
    rows = []
    order = d["session"]["labelOrder"]
    for t in d["trials"]:
        labels = [lab for lab in order if lab in t["ratings"]] + [lab for lab in t["ratings"] if lab not in order]
        for lab in labels:
            rows.append(
                [
                    d["session"]["id"],
                    d["participant"]["id"],
                    d["protocol"]["id"],
                    d["protocol"]["version"],
                    d["session"]["startedAt"],
                    d["session"]["completedAt"],
                    t["index"],
                    t["practice"],
                    t["conditionId"],
                    t["condition"]["head"],
                    *(t.get("identity", {}).get(k) for k in ("id", "sex", "age", "ancestry")),
                    t["condition"]["distance"],
                    t["condition"]["view"],
                    t["condition"]["intensity"],
                    t["expression"],
                    lab,
                    order.index(lab) + 1 if lab in order else None,
                    t["ratings"][lab],
                    d["protocol"]["scale"]["points"],
                    t["naturalness"],
                    t["nrShows"],
                    t["responseTimeMs"],
                ]
            )
    return rows


def psychds_files(docs: Iterable[ResultsDocument], exported_at: str) -> dict[str, str]:
    """The dataset's files by path (``dataset_description.json`` first, then ``data/…`` in input order).

    Raises
    ------
    InputError
        When there is no document: a Psych-DS dataset needs at least one data file.
    """
    dictionary = _dictionary()
    cols = [v["name"] for v in dictionary["variables"]]
    files: dict[str, str] = {}
    protocols: dict[str, str] = {}
    sessions = trials = 0
    for rd in docs:
        d = rd.data
        protocols[d["protocol"]["id"]] = d["protocol"]["title"]
        base = f"study-{keyword_value(d['protocol']['id'])}_subject-{keyword_value(d['participant']['id'])}"
        name, k = f"data/{base}_data.csv", 2
        while name in files:
            name, k = f"data/{base}_session-{k}_data.csv", k + 1
        lines = [",".join(cols)] + [",".join(_cell(c) for c in r) for r in _rows(d)]
        files[name] = "\r\n".join(lines) + "\r\n"
        sessions += 1
        trials += len(d["trials"])
    if sessions == 0:
        raise InputError("<inputs>", "$", "no sessions: a Psych-DS dataset needs at least one data file")
    titles = list(protocols.values())
    description = {
        "@context": "https://schema.org",
        "@type": "Dataset",
        "name": titles[0] if len(titles) == 1 else "emoface results",
        "description": (
            "Ratings of dynamic facial expressions of emotion on virtual heads (emoface; Broekens, Qu & Brinkman), "
            f"protocol {', '.join(protocols)}: {sessions} session(s), {trials} trial(s). "
            f"One row per trial and rated label; exported {exported_at}."
        ),
        "schemaVersion": dictionary["schemaVersion"],
        "dateCreated": exported_at,
        "keywords": ["emotion", "facial expression", "virtual character", "perception"],
        "variableMeasured": [
            {
                "@type": "PropertyValue",
                "name": v["name"],
                "description": v["description"],
                **({"unitText": v["unitText"]} if v.get("unitText") else {}),
            }
            for v in dictionary["variables"]
        ],
    }
    return {"dataset_description.json": json.dumps(description, indent=2, ensure_ascii=False) + "\n", **files}


def write_psychds(docs: Iterable[ResultsDocument], out: str | Path, exported_at: str | None = None) -> list[Path]:
    """Write the dataset to the folder ``out``, or to a zip when ``out`` ends with ``.zip`` (one
    folder ``emoface-psychds-<date>/`` inside, as the server's). Returns the files written."""
    at = exported_at or iso_now()
    files = psychds_files(docs, at)
    out = Path(out)
    if out.suffix.lower() == ".zip":
        out.parent.mkdir(parents=True, exist_ok=True)
        root = f"emoface-psychds-{at[:10]}/"
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
            for path, text in files.items():
                z.writestr(root + path, text.encode("utf-8"))
        return [out]
    written = []
    for path, text in files.items():
        p = out / path
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(text.encode("utf-8"))
        written.append(p)
    return written
