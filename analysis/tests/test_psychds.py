"""``emoface-analysis export --psych-ds``: the Psych-DS dataset of the inputs. The full check against
the Psych-DS rules, and byte equality with the server's export, is tests/server/psychds.test.ts; here:
the layout, the keyword file names, the dictionary and the rows."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import re
import zipfile
from pathlib import Path

from emoface_analysis.cli import main
from emoface_analysis.io import load_inputs
from emoface_analysis.psychds import _cell, columns, keyword_value, psychds_files

JS = Path(__file__).parent / "fixtures" / "jspsych"
DATAFILE = re.compile(r"^([a-z]+-[a-zA-Z0-9]+)(_[a-z]+-[a-zA-Z0-9]+)*_data\.csv$")


def _run(*args: str) -> str:
    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        assert main(list(args)) == 0, e.getvalue()
    return o.getvalue()


def test_folder_dataset_from_a_server_export(tmp_path, fixture_docs):
    _run("export", "--psych-ds", str(tmp_path / "ds"), "--exported-at", "2026-02-03T04:05:06.000Z", "-q",
         str(Path(__file__).parent / "fixtures" / "sim19-export.json"))
    meta = json.loads((tmp_path / "ds" / "dataset_description.json").read_text())
    assert meta["@context"] == "https://schema.org" and meta["@type"] == "Dataset"
    assert meta["name"] and meta["description"].endswith("exported 2026-02-03T04:05:06.000Z.")
    measured = [v["name"] for v in meta["variableMeasured"]]
    assert measured == columns()
    data = sorted((tmp_path / "ds" / "data").iterdir())
    assert len(data) == 19
    n_rows = 0
    for f in data:
        assert DATAFILE.match(f.name), f.name
        rows = list(csv.reader(f.open(newline="", encoding="utf-8")))
        assert rows[0] == measured
        assert all(len(r) == len(rows[0]) for r in rows[1:])
        n_rows += len(rows) - 1
    # One row per trial × label: 19 participants × 61 trials × 10 labels.
    assert n_rows == sum(len(d.data["trials"]) * 10 for d in fixture_docs) == 19 * 61 * 10


def test_zip_of_jspsych_data_has_one_dataset_folder(tmp_path):
    _run("export", "--psych-ds", str(tmp_path / "ds.zip"), "--exported-at", "2026-02-03T04:05:06.000Z", "-q",
         str(JS / "jatos-results.txt"))
    with zipfile.ZipFile(tmp_path / "ds.zip") as z:
        names = sorted(z.namelist())
    assert names == [
        "emoface-psychds-2026-02-03/data/study-broekens2010_subject-jspsychsim1_data.csv",
        "emoface-psychds-2026-02-03/data/study-broekens2010_subject-jspsychsim2_data.csv",
        "emoface-psychds-2026-02-03/data/study-broekens2010_subject-jspsychsim3_data.csv",
        "emoface-psychds-2026-02-03/dataset_description.json",
    ]


def test_rows_are_the_trials_in_label_order():
    [d] = load_inputs([JS / "keyboard.json"])
    files = psychds_files([d], "2026-02-03T04:05:06.000Z")
    [(name, text)] = [(k, v) for k, v in files.items() if k.startswith("data/")]
    assert name == "data/study-broekens2010_subject-jspsychkb1_data.csv"
    rows = list(csv.DictReader(io.StringIO(text)))
    assert len(rows) == 3 * 10
    second = rows[10:20]
    assert [r["label"] for r in second] == d.data["session"]["labelOrder"]
    assert [r["rating"] for r in second] == list("1234543212")
    assert [r["label_position"] for r in second] == [str(k) for k in range(1, 11)]
    assert second[0]["practice"] == "false" and rows[0]["practice"] == "true"
    assert second[0]["completed_at"] == ""


def test_cells_as_the_server_writes_them():
    assert [_cell(x) for x in (None, True, 3, 3.0, 2.4, "a,b", 'say "hi"', "=SUM(A1)", "-x")] == [
        "", "true", "3", "3", "2.4", '"a,b"', '"say ""hi"""', "'=SUM(A1)", "'-x",
    ]
    assert keyword_value("psy/2 (lab B)") == "psy2labB" and keyword_value("__") == "unknown"
