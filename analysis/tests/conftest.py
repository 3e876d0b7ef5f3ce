"""Shared fixtures: the committed 19-participant data set and its results, computed once."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402

from emoface_analysis.analyses import cell_means  # noqa: E402
from emoface_analysis.io import load_inputs  # noqa: E402
from emoface_analysis.pipeline import run_all  # noqa: E402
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
def fixture_results(fixture_trials):
    trials, design = fixture_trials
    return run_all(trials, design).tables
