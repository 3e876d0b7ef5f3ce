"""The synthetic participants: valid documents, seeded, and an end-to-end test of the analysis."""

from __future__ import annotations

import pytest

from emoface_analysis import (
    cell_means,
    factorial_effects,
    main_effects,
    multivariate_tests,
    table2,
)
from emoface_analysis.io import validate_document
from emoface_analysis.simulate import Effects, simulate_study
from emoface_analysis.tidy import trials_frame


def test_documents_are_valid_and_seeded():
    a = simulate_study(2, Effects(intensity=0.3), seed=11)
    b = simulate_study(2, Effects(intensity=0.3), seed=11)
    c = simulate_study(2, Effects(intensity=0.3), seed=12)
    assert a == b
    assert a != c
    for i, d in enumerate(a + simulate_study(1, seed=1, detail=False)):
        validate_document(d, f"sim{i}.json")  # raises if invalid
    t = a[0]["trials"]
    assert len(t) == 61 and t[0]["practice"] and not any(x["practice"] for x in t[1:])
    assert sorted((x["conditionId"], x["expression"]) for x in t[1:]) == sorted(
        (c, e) for c in range(1, 7) for e in a[0]["protocol"]["expressions"]
    )
    assert all(x["nrShows"] == len(x["shows"]) for x in t)


@pytest.fixture(scope="module")
def planted():
    """30 participants, a strong intensity effect, no morphology, view or distance effect."""
    docs = simulate_study(30, Effects(intensity=0.4, morphology=0.0, view=0.0, distance=0.0), seed=7, detail=False)
    trials, design = trials_frame([validate_document(d, f"p{i}.json") for i, d in enumerate(docs)])
    return cell_means(trials, design), design


def test_end_to_end_significant_only_where_planted(planted):
    cells, design = planted
    mv = multivariate_tests(cells, design).set_index("effect")
    assert mv.loc["intensity", "p"] < 0.001
    for eff in ("morphology", "view", "distance", "distance:intensity"):
        assert mv.loc[eff, "p"] > 0.05, eff
    assert (mv["df1"] == 13).all() and (mv["df2"] == 30 - 13).all()

    fe = factorial_effects(cells, design)
    tgt = fe[fe["outcome"] == "target_intensity"].set_index("effect")
    assert tgt.loc["intensity", "p"] < 0.001
    assert tgt.loc["intensity", "mean_a"] < tgt.loc["intensity", "mean_b"]  # low < high
    assert tgt.loc["distance", "p"] > 0.05
    assert tgt.loc["distance:intensity", "p"] > 0.05

    me = main_effects(cells, design, "morphology").set_index("outcome")
    assert me.loc["target_intensity", "p"] > 0.05
    assert me.loc["mean_intensity", "p"] > 0.05

    t2 = table2(cells, design)
    assert (t2["t"] < 0).all()  # every expression more intense at high gain


def test_planted_morphology_is_found():
    docs = simulate_study(25, Effects(intensity=0.0, morphology=0.4), seed=8, detail=False)
    trials, design = trials_frame([validate_document(d, f"m{i}.json") for i, d in enumerate(docs)])
    mv = multivariate_tests(cell_means(trials, design), design).set_index("effect")
    assert mv.loc["morphology", "p"] < 0.01
    assert mv.loc["intensity", "p"] > 0.05
