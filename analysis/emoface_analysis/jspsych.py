"""jsPsych data with ``emoface-trial`` rows, as emoface results documents.

Reads what a jsPsych experiment with the ``emoface/jspsych`` plugin leaves behind:

- jsPsych's JSON (``jsPsych.data.get().json()``: an array of trial objects);
- jsPsych's CSV (``.csv()``, what Pavlovia stores; objects are JSON text in their cells);
- JATOS result files holding either: the "export result data" text file (one component result
  per line, or one per file) and the results archive (``.zip`` / ``.jrzip``, one ``data.txt`` per
  component result).

Only the ``emoface-trial`` rows are used (consent forms, questionnaires and the like are left out,
and counted in the progress). Each participant's rows (the ``participant`` column, else
``subject``/``PROLIFIC_PID``, else one per data set) become one results document
(``schemas/results.schema.json``), which is then validated like any other, so the rest of the
analysis sees no difference. The protocol is the one the timeline helper names in each row
(``protocol``: the bundled ``broekens2010``), or one given with ``protocol=``.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import zipfile
from pathlib import Path
from typing import Any, Iterable

from .io import InputError

__all__ = ["is_jspsych_rows", "read_jspsych_file", "jspsych_documents", "parse_jatos_text"]

TRIAL_TYPE = "emoface-trial"
PARTICIPANT_COLUMNS = ("participant", "subject", "subject_id", "PROLIFIC_PID", "participant_id")
# Columns of the plugin's data that are objects or arrays (JSON text in jsPsych's CSV).
_JSON_COLUMNS = ("ratings", "shows", "condition", "label_order", "blend", "identity")
_INT_COLUMNS = ("naturalness", "nr_shows", "response_time_ms", "condition_id", "emoface_index", "seed", "trial_index")


def is_jspsych_rows(doc: Any) -> bool:
    """True for a jsPsych data array (a list of objects, at least one with ``trial_type``)."""
    return isinstance(doc, list) and any(isinstance(r, dict) and "trial_type" in r for r in doc)


def parse_jatos_text(text: str, file: str) -> list[list[dict[str, Any]]]:
    """The data sets of a JATOS result-data text: one JSON array per line (or the whole text)."""
    text = text.strip()
    if not text:
        return []
    try:
        whole = json.loads(text)
        return [whole] if is_jspsych_rows(whole) else _raise_not_jspsych(file, "$")
    except json.JSONDecodeError:
        pass
    sets = []
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            rows = json.loads(line)
        except json.JSONDecodeError as e:
            if line.lstrip().startswith('"') or "trial_type" in line.split("\n", 1)[0]:
                return [_csv_rows(text, file)]  # a CSV in a .txt (a component that submitted .csv())
            raise InputError(file, f"line {n}", f"not a JSON data set: {e.msg} at column {e.colno}") from e
        if not is_jspsych_rows(rows):
            _raise_not_jspsych(file, f"line {n}")
        sets.append(rows)
    return sets


def _raise_not_jspsych(file: str, where: str):
    raise InputError(file, where, "not jsPsych data: expected an array of trials with 'trial_type'")


def _csv_rows(text: str, file: str) -> list[dict[str, Any]]:
    reader = csv.DictReader(io.StringIO(text))
    if not reader.fieldnames or "trial_type" not in reader.fieldnames:
        raise InputError(file, "header", f"not jsPsych CSV: no 'trial_type' column (columns: {reader.fieldnames})")
    rows = []
    for line, raw in enumerate(reader, 2):
        row: dict[str, Any] = {k: v for k, v in raw.items() if k is not None}
        if row.get("trial_type") == TRIAL_TYPE:
            for k in _JSON_COLUMNS:
                if row.get(k) not in (None, ""):
                    try:
                        row[k] = json.loads(row[k])
                    except json.JSONDecodeError as e:
                        raise InputError(file, f"line {line}, column {k}", f"not JSON: {e.msg}") from e
                else:
                    row[k] = None
            for k in _INT_COLUMNS:
                if row.get(k) not in (None, ""):
                    try:
                        row[k] = int(float(row[k]))
                    except ValueError as e:
                        raise InputError(file, f"line {line}, column {k}", f"{row[k]!r} is not a number") from e
            row["practice"] = row.get("practice") == "true"
        rows.append(row)
    return rows


def read_jspsych_file(path: Path) -> list[tuple[str, list[dict[str, Any]]]]:
    """The jsPsych data sets of a file: ``(source, rows)`` per data set.

    ``.csv``: jsPsych CSV; ``.txt``: a JATOS result-data export; ``.zip`` / ``.jrzip``: a JATOS
    results archive (every ``data.txt`` in it); ``.json``: a jsPsych data array.
    """
    name = path.name.lower()
    if name.endswith((".zip", ".jrzip")):
        out = []
        try:
            with zipfile.ZipFile(path) as z:
                for entry in sorted(z.namelist()):
                    base = entry.rsplit("/", 1)[-1]
                    if base not in ("data.txt", "data.json", "data.csv") or z.getinfo(entry).file_size == 0:
                        continue
                    text = z.read(entry).decode("utf-8")
                    src = f"{path}!{entry}"
                    for k, rows in enumerate(parse_jatos_text(text, src)):
                        out.append((src if k == 0 else f"{src}#{k}", rows))
        except zipfile.BadZipFile as e:
            raise InputError(path, "$", f"not a zip archive: {e}") from e
        if not out:
            raise InputError(path, "$", "the archive holds no JATOS result data (no non-empty data.txt)")
        return out
    text = path.read_text(encoding="utf-8")
    if name.endswith(".csv"):
        return [(str(path), _csv_rows(text, str(path)))]
    sets = parse_jatos_text(text, str(path))
    if len(sets) == 1:
        return [(str(path), sets[0])]
    return [(f"{path}#line{k + 1}", rows) for k, rows in enumerate(sets)]


def _digest(records: list[dict[str, Any]]) -> str:
    return hashlib.sha256(json.dumps(records, sort_keys=True).encode()).hexdigest()[:16]


def _participant(rows: list[dict[str, Any]]) -> str | None:
    for col in PARTICIPANT_COLUMNS:
        for r in rows:
            v = r.get(col)
            if v not in (None, ""):
                return str(v)
    return None


def _protocol_for(rows, source, protocols: dict[str, dict[str, Any]]) -> dict[str, Any]:
    ids = {r.get("protocol") for r in rows if r.get("protocol") not in (None, "")}
    if len(ids) > 1:
        raise InputError(source, "protocol", f"the emoface trials name several protocols: {sorted(ids)}")
    pid = next(iter(ids), None)
    if pid is None:
        if len(protocols) == 1:
            return next(iter(protocols.values()))
        raise InputError(
            source, "protocol", f"the emoface trials name no protocol; give one (known: {sorted(protocols)})"
        )
    if pid not in protocols:
        raise InputError(
            source, "protocol", f"protocol {pid!r} is not known (known: {sorted(protocols)}); give its file with --protocol"
        )
    return protocols[pid]


def _condition_id(t: dict[str, Any], proto: dict[str, Any], source: str, where: str) -> int:
    if t.get("condition_id") is not None:
        return int(t["condition_id"])
    c = t.get("condition") or {}
    for pc in proto["conditions"]:
        if (
            pc["head"] == c.get("head")
            and float(pc["distance"]) == float(c.get("distance", -1))
            and pc["view"] == c.get("view")
            and float(proto["gains"][pc["gain"]]) == float(c.get("intensity", -1))
        ):
            return pc["id"]
    raise InputError(source, f"{where}.condition", f"{c!r} is none of protocol {proto['id']!r}'s conditions")


def _trial_record(t: dict[str, Any], index: int, cid: int, source: str, where: str) -> dict[str, Any]:
    missing = [k for k in ("ratings", "naturalness", "nr_shows", "shows", "response_time_ms", "condition") if t.get(k) is None]
    if missing:
        raise InputError(source, where, f"emoface-trial row without {', '.join(missing)}")
    rec = {
        "index": index,
        "practice": bool(t.get("practice", False)),
        "conditionId": cid,
        "condition": t["condition"],
        **({"identity": t["identity"]} if t.get("identity") else {}),
        "expression": t["expression"],
        "ratings": t["ratings"],
        "naturalness": t["naturalness"],
        "nrShows": t["nr_shows"],
        "shows": t["shows"],
        "responseTimeMs": t["response_time_ms"],
    }
    if t.get("label_order") is not None:
        rec["labelOrder"] = t["label_order"]
    return rec


def jspsych_documents(
    sets: Iterable[tuple[str, list[dict[str, Any]]]],
    protocols: dict[str, dict[str, Any]],
    progress=None,
) -> list[tuple[str, dict[str, Any]]]:
    """Results documents (not yet validated) from jsPsych data sets, one per participant.

    Parameters
    ----------
    sets : iterable of (source, rows)
    protocols : dict
        Protocol id → protocol document (the bundled one, plus any given).

    Returns
    -------
    list of (source, document)

    Raises
    ------
    InputError
        When a data set holds no emoface trials, names an unknown protocol, or a row misses a field.
    """
    out = []
    for source, rows in sets:
        groups: dict[str | None, list[dict[str, Any]]] = {}
        for r in rows:
            groups.setdefault(_participant([r]), []).append(r)
        n_other = sum(1 for r in rows if r.get("trial_type") != TRIAL_TYPE)
        found = False
        for who, group in groups.items():
            trials = [r for r in group if r.get("trial_type") == TRIAL_TYPE]
            if not trials:
                continue
            found = True
            proto = _protocol_for(trials, source, protocols)
            pid = who or f"jspsych:{source}"
            records = []
            for k, t in enumerate(trials):
                where = f"$[trial_index={t.get('trial_index', k)}]"
                cid = _condition_id(t, proto, source, where)
                index = int(t["emoface_index"]) if t.get("emoface_index") is not None else k
                records.append(_trial_record(t, index, cid, source, where))
            records.sort(key=lambda x: x["index"])
            label_order = next((t["labelOrder"] for t in records if "labelOrder" in t), None) or [
                lab["id"] for lab in proto["labels"]
            ]
            started = next((s["startedAt"] for t in records for s in t["shows"] if s.get("startedAt")), None)
            seeds = {t.get("seed") for t in trials if t.get("seed") is not None}
            version = next((str(t["plugin_version"]) for t in trials if t.get("plugin_version")), "0.0.0")
            doc = {
                "schemaVersion": "emoface-results/1",
                "emofaceVersion": version,
                "protocol": proto,
                "participant": {"id": pid},
                "session": {
                    # Stable for the same data wherever it is read from (JSON, CSV, JATOS), so the
                    # same session given twice is caught as a duplicate.
                    "id": f"jspsych:{pid[:80]}:{_digest(records)}",
                    "seed": int(next(iter(seeds))) if len(seeds) == 1 else 0,
                    "labelOrder": label_order,
                    "trialOrder": [
                        {"conditionId": t["conditionId"], "expression": t["expression"]}
                        for t in records
                        if not t["practice"]
                    ],
                    "startedAt": started or "1970-01-01T00:00:00.000Z",
                    "completedAt": None,
                },
                "trials": records,
            }
            out.append((source if len(groups) == 1 else f"{source}#{pid}", doc))
            if progress:
                progress(f"jsPsych: {len(trials)} emoface trials of {pid} in {source} ({n_other} other rows left out)")
        if not found:
            raise InputError(source, "$", f"no '{TRIAL_TYPE}' rows in this jsPsych data ({len(rows)} rows)")
    return out
