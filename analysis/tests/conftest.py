"""Shared fixtures: the committed 19-participant data set, and one run of the report command on
it whose stats.json the tests check (against R, the paper's values, the documented keys)."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from emoface_analysis.means import cell_means  # noqa: E402
from emoface_analysis.io import load_inputs  # noqa: E402
from emoface_analysis.cli import main  # noqa: E402
from emoface_analysis.tidy import trials_frame  # noqa: E402

FIXTURES = Path(__file__).parent / "fixtures"
FIXTURE = FIXTURES / "sim19-export.json"
REFERENCE_CSV = Path(__file__).parents[1] / "reference" / "reference-values.csv"


@pytest.fixture(scope="session")
def fixture_docs():
    return load_inputs([FIXTURE])


@pytest.fixture(scope="session")
def fixture_trials(fixture_docs):
    return trials_frame(fixture_docs)


@pytest.fixture(scope="session")
def fixture_cells(fixture_trials):
    trials, design = fixture_trials
    return cell_means(trials, design), design


@pytest.fixture(scope="session")
def report_run(tmp_path_factory):
    """``emoface-analysis report <fixture> --out <tmp>``, once: (out dir, stdout, stderr)."""
    out = tmp_path_factory.mktemp("report")
    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        assert main(["report", str(FIXTURE), "--out", str(out)]) == 0
    return out, o.getvalue(), e.getvalue()


@pytest.fixture(scope="session")
def fixture_results(report_run):
    """The report's stats.json as DataFrames, one per key (correlation: one row)."""
    s = json.loads((report_run[0] / "stats.json").read_text())
    tables = {}
    for k, v in s.items():
        if isinstance(v, list) and v and isinstance(v[0], dict):
            tables[k] = pd.DataFrame(v)
    tables["correlation"] = pd.DataFrame([s["correlation"]])
    return tables
