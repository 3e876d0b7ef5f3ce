"""Participant means and the one complete-case rule: a participant enters an analysis (or a
figure) only with every cell (condition × expression) of the conditions it uses."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pytest

from emoface_analysis import (
    FACTORS,
    cell_means,
    complete_participants,
    condition_means,
    correlation,
    factor_means,
    participant_means,
    profile_means,
    table2,
    table3,
)
from emoface_analysis import figures as F


@pytest.fixture(scope="module")
def incomplete(fixture_trials):
    """The fixture without sim-007's trial of 'sad' in condition 2 (male, 3 m, high)."""
    trials, design = fixture_trials
    gone = (trials["participant"] == "sim-007") & (trials["condition_id"] == 2) & (trials["expression"] == "sad")
    return cell_means(trials[~gone], design), design


def test_complete_participants(incomplete):
    cells, _design = incomplete
    assert len(complete_participants(cells, (1, 3))) == 19
    who = complete_participants(cells, (1, 2, 3))
    assert len(who) == 18 and "sim-007" not in who
    assert list(who) == sorted(who)


def test_means_over_complete_participants_only(incomplete):
    cells, _design = incomplete
    m = participant_means(cells, (1, 3), ["joy"], by_expression=False)
    assert len(m) == 19
    # the condition 1 means of a factor whose other level needs condition 2: sim-007 is out
    a, b = factor_means(cells, FACTORS["intensity"], ["joy"], by_expression=True)
    assert a.index.equals(b.index) and a.index.get_level_values("participant").nunique() == 18
    di = condition_means(cells, (1, 2, 4, 5), ["joy"], by_expression=False)
    assert all(len(v) == 18 and v.index.equals(di[1].index) for v in di.values())
    assert profile_means(cells, ["joy"]).index.get_level_values("participant").nunique() == 18
    # a participant's mean over conditions is the mean of their cell means
    one = cells[(cells["participant"] == "sim-001") & cells["condition_id"].isin((1, 3))]["joy"].mean()
    assert m.loc["sim-001", "joy"] == pytest.approx(one, rel=1e-12)


def test_tables_figures_and_correlation_agree_on_n(incomplete):
    cells, design = incomplete
    assert set(table2(cells, design)["n"]) == {18}
    assert set(table3(cells, design)["n"]) == {18}
    assert correlation(cells, design)["n"].iloc[0] == 18  # all six conditions
    for fig in (F.fig2_distance_intensity, F.fig3_target_low_high, F.fig5_naturalness, F.fig8_frustration):
        assert fig(cells).get_title(loc="right").startswith("n = 18 participants"), fig.__name__
    assert "n = 18," in F.fig7_profiles(cells).get_suptitle()
    plt.close("all")
