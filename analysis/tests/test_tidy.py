"""Outcomes per trial: rescaling, mean and target intensity, the long CSV."""

from __future__ import annotations

import numpy as np
import pytest

from emoface_analysis.io import validate_document
from emoface_analysis.simulate import simulate_study
from emoface_analysis.tidy import long_frame, trials_frame


def test_rescaling_and_derived_outcomes():
    doc = simulate_study(1, seed=4)[0]
    t = next(t for t in doc["trials"] if not t["practice"])
    t["ratings"] = {lab: 1 for lab in t["ratings"]}
    t["ratings"][t["expression"]] = 5
    t["ratings"]["evil" if t["expression"] != "evil" else "joy"] = 3
    t["naturalness"] = 4
    trials, design = trials_frame([validate_document(doc, "d.json")])
    row = trials[trials["trial"] == t["index"]].iloc[0]
    assert row[t["expression"]] == 1.0  # (5 - 1) / 4
    assert row["target_intensity"] == 1.0
    assert row["naturalness"] == 0.75  # (4 - 1) / 4
    assert row["mean_intensity"] == pytest.approx((1.0 + 0.5) / 10)
    assert row["nrShows"] == t["nrShows"]
    assert design.mv_outcomes == design.labels + ["naturalness", "nrShows", "target_intensity"]
    assert len(design.outcomes) == 14


def test_fixture_trials(fixture_trials):
    trials, design = fixture_trials
    assert len(trials) == 19 * 60
    assert trials.groupby("participant").size().eq(60).all()
    lab = trials[design.labels].to_numpy()
    assert lab.min() >= 0 and lab.max() <= 1
    np.testing.assert_allclose(trials["mean_intensity"], lab.mean(axis=1))


def test_long_frame(fixture_trials):
    trials, design = fixture_trials
    long = long_frame(trials, design)
    assert len(long) == len(trials) * 14
    assert list(long.columns[-2:]) == ["outcome", "value"]
    assert set(long["outcome"]) == set(design.outcomes)


def test_incomplete_participant_is_left_out_only_where_needed(fixture_trials):
    from emoface_analysis import cell_means, main_effects, multivariate_tests, table3

    trials, design = fixture_trials
    gone = (trials["participant"] == "sim-004") & (trials["condition_id"] == 6) & (trials["expression"] == "joy")
    cells = cell_means(trials[~gone], design)
    mv = multivariate_tests(cells, design).set_index("effect")
    assert mv.loc["view", "n"] == 18 and mv.loc["view", "df2"] == 5
    assert mv.loc["morphology", "n"] == 19
    assert set(main_effects(cells, design, "view")["df2"]) == {17}
    assert set(table3(cells, design)["n"]) == {19}  # conditions 1-3 are complete


def test_other_protocol_is_refused_with_the_condition():
    from emoface_analysis.pipeline import run_all

    docs = simulate_study(2, seed=2, detail=False)
    for d in docs:
        d["protocol"]["conditions"][1]["distance"] = 5
    trials, design = trials_frame([validate_document(d, f"d{i}.json") for i, d in enumerate(docs)])
    with pytest.raises(
        ValueError, match=r"condition 2 is \(gain, head, distance, view\) = \('high', 'male', 5.0, 'frontal'\)"
    ):
        run_all(trials, design)
