"""Input: results files, folders and exports, validated against the repo's schemas."""

from __future__ import annotations

import copy
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import emoface_analysis
from emoface_analysis.io import (
    SCHEMA_NAMES,
    InputError,
    default_protocol_path,
    load_inputs,
    schema_dir,
    validate_document,
)
from emoface_analysis.simulate import simulate_study, write_study
from emoface_analysis.tidy import trials_frame


@pytest.fixture(scope="module")
def doc():
    return simulate_study(1, seed=3)[0]


def _write(tmp_path, d, name="r.json"):
    p = tmp_path / name
    p.write_text(json.dumps(d))
    return p


def test_fixture_export_loads(fixture_docs):
    assert len(fixture_docs) == 19
    assert fixture_docs[0].source.endswith("sim19-export.json#/results/0")


def test_folder_and_single_files(tmp_path):
    docs = simulate_study(3, seed=5)
    write_study(docs, tmp_path / "folder")
    got = load_inputs([tmp_path / "folder"])
    assert [d.data["participant"]["id"] for d in got] == ["sim-001", "sim-002", "sim-003"]
    one = load_inputs([tmp_path / "folder" / "sim-002-s1.json"])
    assert len(one) == 1 and one[0].data["participant"]["id"] == "sim-002"


def test_rating_of_wrong_type_names_file_and_path(tmp_path, doc):
    bad = copy.deepcopy(doc)
    bad["trials"][3]["ratings"]["joy"] = "5"
    p = _write(tmp_path, bad)
    with pytest.raises(InputError) as e:
        load_inputs([p])
    assert e.value.file == str(p)
    assert e.value.path == "$.trials[3].ratings.joy"
    assert "is not of type 'integer'" in str(e.value)


def test_missing_field_names_the_trial(tmp_path, doc):
    bad = copy.deepcopy(doc)
    del bad["trials"][2]["naturalness"]
    with pytest.raises(InputError) as e:
        load_inputs([_write(tmp_path, bad)])
    assert e.value.path == "$.trials[2]"
    assert "'naturalness' is a required property" in e.value.message


def test_rating_above_the_scale(tmp_path, doc):
    bad = copy.deepcopy(doc)
    bad["trials"][5]["ratings"]["sad"] = 7  # schema allows up to 11; the protocol has 5 points
    with pytest.raises(InputError, match=r"\$\.trials\[5\]\.ratings\.sad: 7 is above the scale's 5 points"):
        load_inputs([_write(tmp_path, bad)])


def test_unknown_expression_and_condition(tmp_path, doc):
    bad = copy.deepcopy(doc)
    bad["trials"][1]["expression"] = "bored"
    with pytest.raises(InputError, match=r"\$\.trials\[1\]\.expression: 'bored' is not an expression"):
        load_inputs([_write(tmp_path, bad)])
    bad = copy.deepcopy(doc)
    bad["trials"][1]["conditionId"] = 9
    with pytest.raises(InputError, match=r"\$\.trials\[1\]\.conditionId: 9 is not a condition"):
        load_inputs([_write(tmp_path, bad)])


def test_bad_protocol_inside_the_document(tmp_path, doc):
    bad = copy.deepcopy(doc)
    bad["protocol"]["scale"]["points"] = 1
    with pytest.raises(InputError) as e:
        load_inputs([_write(tmp_path, bad)])
    assert e.value.path == "$.protocol.scale.points"


def test_export_entry_error_names_the_result(tmp_path):
    docs = simulate_study(2, seed=1, detail=False)
    docs[1]["trials"][4]["nrShows"] = 0
    p = tmp_path / "export.json"
    write_study(docs, p, export=True)
    with pytest.raises(InputError) as e:
        load_inputs([p])
    assert e.value.path == "$.results[1].trials[4].nrShows"


def test_not_json_and_unknown_version(tmp_path):
    p = tmp_path / "broken.json"
    p.write_text('{"schemaVersion": ')
    with pytest.raises(InputError, match="broken.json: \\$: not valid JSON"):
        load_inputs([p])
    with pytest.raises(InputError, match="schemaVersion"):
        validate_document({"schemaVersion": "other/1"}, "x.json")
    with pytest.raises(InputError, match="no such file"):
        load_inputs([tmp_path / "nope.json"])


def test_duplicate_session_is_an_error(tmp_path, doc):
    a = _write(tmp_path, doc, "a.json")
    b = _write(tmp_path, doc, "b.json")
    with pytest.raises(InputError, match="already read from"):
        load_inputs([a, b])


def test_practice_trials_and_pilot_sessions_are_excluded(tmp_path):
    docs = simulate_study(3, seed=9)
    assert docs[0]["trials"][0]["practice"] is True
    docs[2]["session"]["pilot"] = True
    write_study(docs, tmp_path)
    trials, _ = trials_frame(load_inputs([tmp_path]))
    assert len(trials) == 2 * 60
    assert set(trials["participant"]) == {"sim-001", "sim-002"}
    assert 0 not in set(trials["trial"])  # index 0 is the practice trial


def test_bad_date_time(tmp_path, doc):
    bad = copy.deepcopy(doc)
    bad["session"]["startedAt"] = "yesterday"
    with pytest.raises(InputError) as e:
        load_inputs([_write(tmp_path, bad)])
    assert e.value.path == "$.session.startedAt"
    assert "is not a 'date-time'" in e.value.message


def test_bad_enum_value_names_the_value_and_the_allowed_ones(tmp_path, doc):
    bad = copy.deepcopy(doc)
    bad["trials"][0]["condition"]["view"] = "oblique"
    with pytest.raises(InputError) as e:
        load_inputs([_write(tmp_path, bad)])
    assert e.value.path == "$.trials[0].condition.view"
    assert e.value.message == "'oblique' is not one of ['frontal', 'lateral']"


def test_a_long_bad_value_is_cut_short(tmp_path, doc):
    bad = copy.deepcopy(doc)
    bad["trials"] = {"x": "y" * 5000}
    with pytest.raises(InputError) as e:
        load_inputs([_write(tmp_path, bad)])
    assert e.value.path == "$.trials"
    assert len(e.value.message) < 400 and "is not of type 'array'" in e.value.message


def test_the_schemas_are_the_repos_own(monkeypatch):
    monkeypatch.delenv("EMOFACE_SCHEMAS", raising=False)
    repo = Path(__file__).resolve().parents[2]
    d = schema_dir()
    for name in SCHEMA_NAMES:
        assert (d / name).read_bytes() == (repo / "schemas" / name).read_bytes()
    assert default_protocol_path().read_bytes() == (repo / "src/study/protocols/broekens2010.json").read_bytes()


def test_an_installed_copy_outside_the_repo_finds_its_schemas(tmp_path):
    # A wheel holds copies of the package's schemas/ and protocols/ symlinks: copy the package the same way.
    pkg = Path(emoface_analysis.__file__).parent
    site = tmp_path / "site"
    shutil.copytree(pkg, site / "emoface_analysis", ignore=shutil.ignore_patterns("__pycache__"))
    assert not (site / "emoface_analysis" / "schemas").is_symlink()
    env = {k: v for k, v in os.environ.items() if k not in ("EMOFACE_SCHEMAS", "PYTHONPATH")}
    code = (
        "import emoface_analysis.io as io; "
        "print(io.schema_dir()); print(io.default_protocol_path()); "
        "assert io.load_default_protocol()['id'] == 'broekens2010'"
    )
    r = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env={**env, "PYTHONPATH": str(site)},
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 0, r.stderr
    schemas, protocol = r.stdout.split()
    assert schemas == str(site / "emoface_analysis" / "schemas")
    assert protocol == str(site / "emoface_analysis" / "protocols" / "broekens2010.json")


def test_missing_schemas_name_where_they_were_looked_for(monkeypatch, tmp_path):
    monkeypatch.setenv("EMOFACE_SCHEMAS", str(tmp_path))
    with pytest.raises(FileNotFoundError, match=f"results.schema.json not found in {tmp_path}"):
        validate_document({"schemaVersion": "emoface-results/1"})
