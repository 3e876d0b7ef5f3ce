"""The analysis registry drives run_all, the paper comparison, stats.json and the report: a
statistic registered here (one function, one entry) shows up in all four, in registry order."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from emoface_analysis import sections
from emoface_analysis.paper import PaperColumns
from emoface_analysis.pipeline import run_all
from emoface_analysis.registry import ANALYSES, Analysis, Section, register, stats_keys, unregister
from emoface_analysis.report import write_report


def _toy(ctx):
    # sees the tables of the analyses before it (here: Table 2)
    return pd.DataFrame([dict(x="toy", n_rows=len(ctx.tables["table2"]), r=0.5, p=0.01)])


TOY = Analysis(
    "toy",
    _toy,
    "a toy statistic: the number of Table 2 rows",
    PaperColumns("correlation", (), ("r", "p")),  # the paper's r = .50, p < .05
    Section(
        "Toy: rows of Table 2",
        "toy",
        sections.table(["x", "n_rows", "r", "p", "paper_r", "paper_p", "agrees"], "A toy."),
    ),
)


@pytest.fixture
def toy():
    register(TOY, after="table2")
    try:
        yield TOY
    finally:
        unregister("toy")


def test_a_registered_analysis_appears_everywhere(toy, fixture_trials, tmp_path):
    trials, design = fixture_trials
    keys = [a.key for a in ANALYSES]
    assert keys[keys.index("table2") + 1] == "toy"
    assert list(stats_keys()) == keys and stats_keys()["toy"] == toy.description

    res = run_all(trials, design)
    assert list(res.tables) == keys
    row = res.tables["toy"].iloc[0]
    assert (row["n_rows"], row["paper_r"], row["paper_p"], row["agrees"]) == (10, 0.5, "<0.05", True)

    write_report(trials, design, tmp_path)
    s = json.loads((tmp_path / "stats.json").read_text())
    assert s["toy"] == [dict(x="toy", n_rows=10, r=0.5, p=0.01, paper_r=0.5, paper_p="<0.05", agrees=True)]
    assert [k for k in s if k in stats_keys()] == keys  # stats.json in registry order
    md = (tmp_path / "report.md").read_text()
    at = md.index("## Toy: rows of Table 2")
    assert md.index("## Table 2.") < at < md.index("## Table 3.")
    assert "A toy." in md[at:] and "| toy " in md[at:]
    html = (tmp_path / "report.html").read_text()
    assert '<h2 id="toy">Toy: rows of Table 2</h2>' in html


def test_unregistered_is_gone(toy):
    unregister("toy")
    assert "toy" not in stats_keys()
    register(TOY)  # for the fixture's teardown
    assert list(stats_keys())[-1] == "toy"


def test_every_registered_analysis_is_in_stats_json_and_the_report(report_run):
    out = report_run[0]
    s = json.loads((out / "stats.json").read_text())
    md = (out / "report.md").read_text()
    at = 0
    for a in ANALYSES:
        assert a.key in s, a.key
        assert isinstance(s[a.key], dict if a.one_row else list), a.key
        if a.paper is not None:
            rows = [s[a.key]] if a.one_row else s[a.key]
            assert any(k == "paper" or k.startswith("paper_") for k in rows[0]), a.key
        if a.section is not None:
            at = md.index(f"## {a.section.title}\n", at)  # sections in registry order
    assert md.index("## Figures", at)


def test_register_refuses_taken_keys_and_unknown_places(toy):
    with pytest.raises(ValueError, match=r"analysis key 'toy' is taken; registered: \["):
        register(TOY)
    with pytest.raises(ValueError, match=r"analysis key 'figures' is taken; .*reserved: \[.*'figures'"):
        register(Analysis("figures", _toy, "clashes with stats.json's figures"))
    with pytest.raises(ValueError, match=r"after='nope' is no registered analysis; registered: \['multivariate'"):
        register(Analysis("other", _toy, "x"), after="nope")
    with pytest.raises(KeyError, match="no analysis 'nope'; registered:"):
        unregister("nope")


def test_run_all_refuses_duplicate_keys(fixture_trials):
    trials, design = fixture_trials
    with pytest.raises(ValueError, match=r"analysis keys must be unique, got \['toy', 'toy'\]"):
        run_all(trials, design, analyses=[TOY, TOY])
