"""Identity as a factor (emoface_analysis/identity.py) against an independent implementation
(R 4.2.2: stats::manova, car 3.1-1) on the committed fixtures identity-between.json and
identity-within.json (made by tests/fixtures/make_identity.py). The R script is
analysis/reference/identity.R; its output, reference/identity-values.csv, is committed, and each
number below is quoted from it with the R call that produced it. ``m`` is the participant × level
means of the 13 independent outcomes (cell means first, as in the morphology test).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from emoface_analysis.identity import hotelling_lawley, identity_means, identity_tests
from emoface_analysis.io import load_inputs
from emoface_analysis.tidy import trials_frame

FIXTURES = Path(__file__).parent / "fixtures"
REFERENCE_CSV = Path(__file__).parents[1] / "reference" / "identity-values.csv"
REL = 1e-7  # R prints 10 significant digits


@pytest.fixture(scope="module")
def between():
    trials, design = trials_frame(load_inputs([FIXTURES / "identity-between.json"]))
    return identity_tests(trials, design).set_index("factor"), trials, design


@pytest.fixture(scope="module")
def within():
    trials, design = trials_frame(load_inputs([FIXTURES / "identity-within.json"]))
    return identity_tests(trials, design).set_index("factor"), trials, design


def test_trials_carry_the_head_shown(between):
    _, trials, _ = between
    assert trials["head"].unique().tolist() == ["adults"]
    assert sorted(trials["head_id"].unique()) == [
        "female-old-african",
        "female-young-asian",
        "female-young-caucasian",
        "male-old-asian",
        "male-young-african",
        "male-young-caucasian",
    ]
    # every participant saw one head; each head 6 participants
    assert (trials.groupby("participant")["head_id"].nunique() == 1).all()
    assert (trials.groupby("head_id")["participant"].nunique() == 6).all()
    row = trials[trials["head_id"] == "male-old-asian"].iloc[0]
    assert (row["head_sex"], row["head_age"], row["head_ancestry"]) == ("male", "old", "asian")


def test_between_participants_manova_matches_R(between):
    t, _, _ = between
    assert t["design"].tolist() == ["between"] * 4
    assert t["levels"].tolist() == [6, 2, 2, 3]
    # R: summary(manova(Y ~ factor(m$level)), test = "Hotelling-Lawley")$stats   (head: 6 levels)
    r = t.loc["head"]
    assert r["trace"] == pytest.approx(6.910704829, rel=REL)
    assert r["F"] == pytest.approx(1.743623988, rel=REL)
    assert (r["df1"], r["df2"]) == pytest.approx((65, 82), rel=REL)
    assert r["p"] == pytest.approx(0.008693312412, rel=1e-6)
    # R: the same for age (2 levels: exact F, Hotelling's two-sample T² = (N − 2) × trace)
    r = t.loc["age"]
    assert r["trace"] == pytest.approx(3.385234637, rel=REL)
    assert r["T2"] == pytest.approx(34 * 3.385234637, rel=REL)
    assert r["F"] == pytest.approx(5.728858616, rel=REL)
    assert (r["df1"], r["df2"]) == (13, 22)
    assert r["p"] == pytest.approx(0.0001790389518, rel=1e-6)


def test_within_participants_hotelling_matches_R(within):
    t, _, _ = within
    assert t.index.tolist() == ["head", "age", "ancestry"]  # both heads are female
    assert t["design"].tolist() == ["within"] * 3
    # R: D <- young − old contrast scores; fit <- lm(D ~ 1); car::linearHypothesis(fit, "(Intercept) = 0")
    r = t.loc["age"]
    assert r["T2"] == pytest.approx(169.0518257, rel=REL)
    assert r["F"] == pytest.approx(4.790942429, rel=REL)
    assert (r["df1"], r["df2"], r["n"]) == (13, 7, 20)
    assert r["p"] == pytest.approx(0.02275859333, rel=1e-6)
    # head and ancestry are the same contrast here (two heads: young caucasian, old african)
    assert t.loc["head", "F"] == pytest.approx(r["F"], rel=1e-12)
    assert t.loc["ancestry", "F"] == pytest.approx(r["F"], rel=1e-12)


def test_planted_age_effect_is_found_and_no_sex_effect(between, within):
    t, _, _ = between
    assert t.loc["age", "p"] < 0.001  # old heads rated 50 % lower
    assert t.loc["sex", "p"] > 0.05
    assert within[0].loc["age", "p"] < 0.05  # 20 % lower on the old head


def test_every_reference_value():
    """All values of identity-values.csv."""
    tables = {}
    for name in ("between", "within"):
        trials, design = trials_frame(load_inputs([FIXTURES / f"identity-{name}.json"]))
        tables[name] = identity_tests(trials, design).set_index("factor")
    with REFERENCE_CSV.open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4 * 6 + 3 * 6
    for r in rows:
        ours = tables[r["fixture"]].loc[r["factor"], r["statistic"]]
        assert float(ours) == pytest.approx(float(r["value"]), rel=1e-6), r


def test_hotelling_lawley_two_groups_is_the_two_sample_T2():
    rng = np.random.default_rng(3)
    y = rng.standard_normal((30, 3))
    y[:12] += [0.8, 0.0, -0.4]
    g = np.array(["a"] * 12 + ["b"] * 18)
    res = hotelling_lawley(y, g)
    a, b = y[g == "a"], y[g == "b"]
    S = ((len(a) - 1) * np.cov(a.T) + (len(b) - 1) * np.cov(b.T)) / (len(y) - 2)
    d = a.mean(0) - b.mean(0)
    t2 = d @ np.linalg.solve(S * (1 / len(a) + 1 / len(b)), d)
    assert res["T2"] == pytest.approx(t2, rel=1e-12)
    assert res["F"] == pytest.approx(t2 * (30 - 3 - 1) / (3 * 28), rel=1e-12)
    assert (res["df1"], res["df2"]) == (3, 26)


def test_identity_means_weight_cells_equally(within):
    _, trials, design = within
    m = identity_means(trials, design, "age")
    assert m.index.names == ["participant", "level"]
    p = m.index.get_level_values("participant")[0]
    sub = trials[(trials["participant"] == p) & (trials["head_age"] == "old")]
    want = sub.groupby(["condition_id", "expression"])["joy"].mean().mean()
    assert m.loc[(p, "old"), "joy"] == pytest.approx(want, rel=1e-12)


def test_paper_protocol_has_no_identity_table(fixture_results, report_run):
    assert "identity" not in fixture_results  # stats.json: an empty list
    report = (report_run[0] / "report.md").read_text()
    assert "No trial showed a head sampled from the head catalogue" in report
