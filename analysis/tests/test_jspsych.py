"""jsPsych data (JSON, CSV, JATOS result files) produced by examples/jspsych.html in Chromium with
real jsPsych 8 (tests/e2e/make-jspsych-fixtures.ts), read as emoface results documents."""

from __future__ import annotations

import contextlib
import io
import json
import zipfile
from pathlib import Path

import pytest

from emoface_analysis.cli import main
from emoface_analysis.io import InputError, load_inputs
from emoface_analysis.tidy import trials_frame

JS = Path(__file__).parent / "fixtures" / "jspsych"


def test_keyboard_run_json_is_the_keys_pressed():
    [d] = load_inputs([JS / "keyboard.json"])
    doc = d.data
    assert doc["participant"]["id"] == "jspsych-kb-1"
    assert doc["protocol"]["id"] == "broekens2010"
    t = doc["trials"]
    assert [x["index"] for x in t] == [0, 1, 2]
    assert [x["practice"] for x in t] == [True, False, False]
    assert (t[0]["expression"], t[0]["conditionId"]) == ("surprised", 1)
    # The digits were pressed in display order (label order); the last one is naturalness.
    order = doc["session"]["labelOrder"]
    for x, digits in zip(t, ["32145234512", "12345432125", "55443322114"]):
        assert [x["ratings"][lab] for lab in order] == [int(c) for c in digits[:10]]
        assert x["naturalness"] == int(digits[10])
        assert x["nrShows"] == len(x["shows"]) == 1
        assert x["labelOrder"] == order
    assert doc["session"]["trialOrder"] == [
        {"conditionId": x["conditionId"], "expression": x["expression"]} for x in t[1:]
    ]


def test_csv_gives_the_same_document_as_json():
    [a] = load_inputs([JS / "keyboard.json"])
    [b] = load_inputs([JS / "keyboard.csv"])
    assert a.data["trials"] == b.data["trials"]
    assert a.data["session"]["labelOrder"] == b.data["session"]["labelOrder"]
    assert a.data["session"]["seed"] == b.data["session"]["seed"] == 524072107


def test_jatos_text_export_one_session_per_line():
    docs = load_inputs([JS / "jatos-results.txt"])
    assert [d.data["participant"]["id"] for d in docs] == ["jspsych-sim-1", "jspsych-sim-2", "jspsych-sim-3"]
    for d in docs:
        real = [t for t in d.data["trials"] if not t["practice"]]
        pairs = {(t["conditionId"], t["expression"]) for t in real}
        assert len(real) == 60 and len(pairs) == 60  # every condition × expression once
    # The orders are seeded per participant: no two participants share one.
    orders = [tuple((t["conditionId"], t["expression"]) for t in d.data["trials"]) for d in docs]
    assert len(set(orders)) == 3
    trials, design = trials_frame(docs)
    assert len(trials) == 180
    assert sorted(trials["participant"].unique()) == ["jspsych-sim-1", "jspsych-sim-2", "jspsych-sim-3"]


def _jatos_archive(path: Path) -> Path:
    """A JATOS results archive: one data.txt per component result (the layout of JATOS 3's export)."""
    lines = (JS / "jatos-results.txt").read_text().splitlines()
    with zipfile.ZipFile(path, "w") as z:
        for k, line in enumerate(lines, 1):
            z.writestr(f"study_result_{k}/comp-result_{10 + k}/data.txt", line)
        z.writestr("study_result_9/comp-result_99/data.txt", "")  # a component that sent nothing
    return path


def test_jatos_archive_reads_every_component_result(tmp_path):
    a = load_inputs([_jatos_archive(tmp_path / "results.jrzip")])
    b = load_inputs([JS / "jatos-results.txt"])
    assert [d.data["trials"] for d in a] == [d.data["trials"] for d in b]
    assert a[0].source.endswith("results.jrzip!study_result_1/comp-result_11/data.txt")


def test_report_command_on_jatos_data(tmp_path):
    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        assert main(["report", str(_jatos_archive(tmp_path / "r.zip")), "--out", str(tmp_path / "out")]) == 0
    stats = json.loads((tmp_path / "out" / "stats.json").read_text())
    assert (stats["n_participants"], stats["n_trials"]) == (3, 180)
    assert "180 trials from 3 participants" in e.getvalue()


def test_bad_jspsych_inputs_name_file_and_place(tmp_path):
    rows = json.loads((JS / "keyboard.json").read_text())
    only_consent = tmp_path / "consent.json"
    only_consent.write_text(json.dumps(rows[:2]))
    with pytest.raises(InputError, match="no 'emoface-trial' rows in this jsPsych data \\(2 rows\\)") as e:
        load_inputs([only_consent])
    assert e.value.file == str(only_consent)

    other = [dict(r, protocol="my-study") if r.get("trial_type") == "emoface-trial" else r for r in rows]
    p = tmp_path / "other.json"
    p.write_text(json.dumps(other))
    with pytest.raises(InputError, match="protocol 'my-study' is not known .*--protocol"):
        load_inputs([p])

    csv = tmp_path / "x.csv"
    csv.write_text("a,b\n1,2\n")
    with pytest.raises(InputError, match="not jsPsych CSV: no 'trial_type' column") as e:
        load_inputs([csv])
    assert e.value.path == "header"

    broken = [dict(r) for r in rows]
    del broken[3]["ratings"]
    p = tmp_path / "broken.json"
    p.write_text(json.dumps(broken))
    with pytest.raises(InputError, match="emoface-trial row without ratings") as e:
        load_inputs([p])
    assert e.value.path == "$[trial_index=3]"


def test_the_same_session_as_json_and_csv_is_not_counted_twice():
    with pytest.raises(InputError, match="session 'jspsych:jspsych-kb-1:[0-9a-f]{16}' already read from .*keyboard.json"):
        load_inputs([JS / "keyboard.json", JS / "keyboard.csv"])
