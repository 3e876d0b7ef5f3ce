"""Our statistics against an independent implementation (R 4.2.2: afex 1.2-1, car 3.1-1, stats) on the
committed fixture tests/fixtures/sim19-export.json (19 simulated participants). "Ours" are the
numbers the report command writes to stats.json (conftest.fixture_results).

The R script is analysis/reference/reference.R; it reads the fixture with jsonlite and
rescales and aggregates it itself. Its output, reference/reference-values.csv, is committed;
R is not needed to run these tests. Each number below is quoted from that output, with the R
call that produced it. ``prof`` is the participant × expression means over conditions 1–3;
``d`` the participant × level × expression means of the factor's two levels.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

REFERENCE_CSV = Path(__file__).parents[1] / "reference" / "reference-values.csv"

REL = 1e-7  # R prints 10 significant digits


def row(df, **keys):
    m = np.ones(len(df), bool)
    for k, v in keys.items():
        m &= (df[k] == v).to_numpy()
    assert m.sum() == 1, keys
    return df[m].iloc[0]


# ---------------------------------------------------------------- Greenhouse–Geisser, Table 3


def test_table3_gg_epsilon_and_F(fixture_results):
    t3 = fixture_results["table3"]
    # R: fit <- afex::aov_ez(id="participant", dv="afraid", data=prof, within="expression",
    #                        anova_table=list(correction="GG")); summary(fit)$pval.adjustments
    r = row(t3, outcome="afraid")
    assert r["eps"] == pytest.approx(0.3819847529, rel=REL)
    assert r["df"] == pytest.approx(3.437862777, rel=REL)
    assert r["error_df"] == pytest.approx(61.88152998, rel=REL)
    assert r["F"] == pytest.approx(93.30726845, rel=REL)
    assert r["p"] == pytest.approx(3.844802025e-24, rel=1e-6)
    # R: afex::aov_ez(id="participant", dv="nrShows", data=prof, within="expression", anova_table=list(correction="GG"))
    r = row(t3, outcome="nrShows")
    assert r["eps"] == pytest.approx(0.6618125044, rel=REL)
    assert r["df"] == pytest.approx(5.956312539, rel=REL)
    assert r["error_df"] == pytest.approx(107.2136257, rel=REL)
    assert r["F"] == pytest.approx(1.444577375, rel=REL)
    assert r["p"] == pytest.approx(0.2048751474, rel=REL)
    # R: afex::aov_ez(id="participant", dv="naturalness", data=prof, within="expression", anova_table=list(correction="GG"))
    r = row(t3, outcome="naturalness")
    assert r["eps"] == pytest.approx(0.6567297248, rel=REL)
    assert r["F"] == pytest.approx(0.5233192005, rel=REL)
    assert r["p"] == pytest.approx(0.7869750457, rel=REL)
    # R: afex::aov_ez(id="participant", dv="target_intensity", data=prof, within="expression", anova_table=list(correction="GG"))
    r = row(t3, outcome="target_intensity")
    assert r["eps"] == pytest.approx(0.6275627989, rel=REL)
    assert r["df"] == pytest.approx(5.64806519, rel=REL)
    assert r["error_df"] == pytest.approx(101.6651734, rel=REL)
    assert r["F"] == pytest.approx(56.6878409, rel=REL)


# ---------------------------------------------------------------- expression × factor, GG


def test_interactions_gg(fixture_results):
    it = fixture_results["interactions"]
    # R: fit <- afex::aov_ez(id="participant", dv="naturalness", data=d, within=c("morphology","expression"),
    #                        anova_table=list(correction="GG")); fit$anova_table["morphology:expression", ]
    r = row(it, effect="morphology:expression", outcome="naturalness")
    assert r["eps"] == pytest.approx(0.6672374374, rel=REL)
    assert r["df1_gg"] == pytest.approx(6.005136936, rel=REL)
    assert r["df2_gg"] == pytest.approx(108.0924649, rel=REL)
    assert r["F"] == pytest.approx(1.914510016, rel=REL)
    assert r["p_gg"] == pytest.approx(0.0848015822, rel=REL)
    # R: afex::aov_ez(id="participant", dv="afraid", data=d, within=c("morphology","expression"), anova_table=list(correction="GG"))
    r = row(it, effect="morphology:expression", outcome="afraid")
    assert r["eps"] == pytest.approx(0.5033066821, rel=REL)
    assert r["F"] == pytest.approx(0.8645801054, rel=REL)
    assert r["p_gg"] == pytest.approx(0.4999200969, rel=REL)
    # R: afex::aov_ez(id="participant", dv="naturalness", data=d, within=c("view","expression"), anova_table=list(correction="GG"))
    r = row(it, effect="view:expression", outcome="naturalness")
    assert r["eps"] == pytest.approx(0.6536525788, rel=REL)
    assert r["df1_gg"] == pytest.approx(5.882873209, rel=REL)
    assert r["F"] == pytest.approx(0.7536263736, rel=REL)
    # R: afex::aov_ez(id="participant", dv="afraid", data=d, within=c("intensity","expression"), anova_table=list(correction="GG"))
    #    (d: low = mean of conditions 4, 5; high = mean of 1, 2)
    r = row(it, effect="intensity:expression", outcome="afraid")
    assert r["eps"] == pytest.approx(0.6298574131, rel=REL)
    assert r["df1_gg"] == pytest.approx(5.668716718, rel=REL)
    assert r["df2_gg"] == pytest.approx(102.0369009, rel=REL)
    assert r["F"] == pytest.approx(3.587015329, rel=REL)
    assert r["p_gg"] == pytest.approx(0.003443152278, rel=1e-6)


# ---------------------------------------------------------------- univariate F(1, n − 1)


def test_main_and_factorial_effects(fixture_results):
    me, fe = fixture_results["main_effects"], fixture_results["factorial_effects"]
    # R: afex::aov_ez(id="participant", dv="target_intensity", data=d, within=c("view","expression"))$anova_table["view", ]
    r = row(me, effect="view", outcome="target_intensity")
    assert (r["df1"], r["df2"]) == (1, 18)
    assert r["F"] == pytest.approx(30.85714286, rel=REL)
    assert r["p"] == pytest.approx(2.83944412e-05, rel=1e-6)
    # R: afex::aov_ez(id="participant", dv="target_intensity", data=d, within=c("morphology","expression"))$anova_table["morphology", ]
    r = row(me, effect="morphology", outcome="target_intensity")
    assert r["F"] == pytest.approx(0.08003952569, rel=REL)
    assert r["p"] == pytest.approx(0.7804716631, rel=REL)
    # R: afex::aov_ez(id="participant", dv="target_intensity", data=di, within=c("distance","intensity"))$anova_table
    assert row(fe, effect="distance", outcome="target_intensity")["F"] == pytest.approx(5.374917054, rel=REL)
    assert row(fe, effect="distance", outcome="target_intensity")["p"] == pytest.approx(0.03239812082, rel=REL)
    assert row(fe, effect="intensity", outcome="target_intensity")["F"] == pytest.approx(200.195122, rel=REL)
    assert row(fe, effect="intensity", outcome="target_intensity")["p"] == pytest.approx(3.411024204e-11, rel=1e-6)
    assert row(fe, effect="distance:intensity", outcome="target_intensity")["F"] == pytest.approx(
        0.0195545899, rel=1e-6
    )
    assert row(fe, effect="distance:intensity", outcome="target_intensity")["p"] == pytest.approx(0.8903410361, rel=REL)


# ---------------------------------------------------------------- Hotelling T², F(13, 6)


def test_hotelling(fixture_results):
    mv = fixture_results["multivariate"].set_index("effect")
    assert (mv["df1"] == 13).all() and (mv["df2"] == 6).all()
    # R: fit <- lm(D ~ 1); lh <- car::linearHypothesis(fit, "(Intercept) = 0")
    #    HL <- sum(diag(lh$SSPH %*% solve(lh$SSPE))); F <- HL * (n - p) / p
    #    (D: female − male, 13 outcomes; stats::anova(fit, test="Hotelling-Lawley") gives the same F)
    assert mv.loc["morphology", "T2"] == pytest.approx(18.04004481, rel=REL)
    assert mv.loc["morphology", "F"] == pytest.approx(0.4625652516, rel=REL)
    assert mv.loc["morphology", "p"] == pytest.approx(0.8850795198, rel=REL)
    # R: same, D = frontal − lateral
    assert mv.loc["view", "T2"] == pytest.approx(158.8607276, rel=REL)
    assert mv.loc["view", "F"] == pytest.approx(4.07335199, rel=REL)
    assert mv.loc["view", "p"] == pytest.approx(0.04731508585, rel=REL)
    # R: same, D = (c1 + c4)/2 − (c2 + c5)/2
    assert mv.loc["distance", "F"] == pytest.approx(1.837597977, rel=REL)
    assert mv.loc["distance", "p"] == pytest.approx(0.2339248205, rel=REL)
    # R: same, D = (c4 + c5)/2 − (c1 + c2)/2
    assert mv.loc["intensity", "T2"] == pytest.approx(906.5752041, rel=REL)
    assert mv.loc["intensity", "F"] == pytest.approx(23.24551805, rel=REL)
    assert mv.loc["intensity", "p"] == pytest.approx(0.0004700867036, rel=1e-6)
    # R: same, D = (c4 − c1) − (c5 − c2)
    assert mv.loc["distance:intensity", "F"] == pytest.approx(1.853376804, rel=REL)
    assert mv.loc["distance:intensity", "p"] == pytest.approx(0.2306006667, rel=REL)


# ---------------------------------------------------------------- paired t


def test_paired_t(fixture_results):
    t2 = fixture_results["table2"]
    # R: t.test(lo$target_intensity[lo$expression=="afraid"], hi$target_intensity[hi$expression=="afraid"], paired=TRUE)
    r = row(t2, expression="afraid")
    assert r["low"] == pytest.approx(0.3815789474, rel=REL)
    assert r["high"] == pytest.approx(0.5394736842, rel=REL)
    assert r["t"] == pytest.approx(-4.8, rel=REL)
    assert r["df"] == 18
    assert r["p"] == pytest.approx(0.0001433977599, rel=1e-6)
    # R: t.test(... "furious" ..., paired=TRUE)
    r = row(t2, expression="furious")
    assert r["t"] == pytest.approx(-5.270628763, rel=REL)
    assert r["p"] == pytest.approx(5.18789151e-05, rel=1e-6)
    pt = fixture_results["paired_tests"]
    # R: t.test(female$naturalness[furious], male$naturalness[furious], paired=TRUE)
    r = row(pt, effect="morphology", expression="furious", outcome="naturalness")
    assert r["t"] == pytest.approx(-3.375, rel=REL)
    assert r["p"] == pytest.approx(0.003373127441, rel=1e-6)
    u = fixture_results["uniqueness"]
    # R: t.test(prof$sad[prof$expression=="sad"], prof$frustrated[prof$expression=="sad"], paired=TRUE)
    r = row(u, expression="sad", label="frustrated")
    assert r["t"] == pytest.approx(18.08898194, rel=REL)
    assert r["p"] == pytest.approx(5.412575603e-13, rel=1e-6)


def test_expression_pairwise(fixture_results):
    pw = fixture_results["expression_pairwise"]
    # R: t.test(prof$naturalness[prof$expression=="enthusiastic"], prof$naturalness[prof$expression=="evil"], paired=TRUE)
    r = row(pw, outcome="naturalness", a="enthusiastic", b="evil")
    assert r["t"] == pytest.approx(0.7504787744, rel=REL)
    assert r["p"] == pytest.approx(0.4626647147, rel=REL)


# ---------------------------------------------------------------- Table 4, Pearson r


def test_table4(fixture_results):
    # R: mean(prof$mean_intensity[prof$expression=="joy"]); mean(prof$target_intensity[...]); tgt / (avg * 10)
    r = row(fixture_results["table4"], expression="joy")
    assert r["average"] == pytest.approx(0.1368421053, rel=REL)
    assert r["target"] == pytest.approx(0.548245614, rel=REL)
    assert r["quality"] == pytest.approx(0.4006410256, rel=REL)


def test_pearson_r(fixture_results):
    c = fixture_results["correlation"].iloc[0]
    # R: cor.test(pm$naturalness, pm$target_intensity, method="pearson")   (pm: participant means, all trials)
    assert c["r"] == pytest.approx(0.6367537863, rel=REL)
    assert c["n"] == 19
    assert c["p"] == pytest.approx(0.003371863296, rel=1e-6)


# ---------------------------------------------------------------- every reference value


def _ours(t, r):
    a, e, o, lv, s = r["analysis"], r["effect"], r["outcome"], r["level"], r["statistic"]
    if a == "table3":
        return row(t["table3"], outcome=o)[s]
    if a == "interaction":
        return row(t["interactions"], effect=e, outcome=o)[s]
    if a == "main":
        return row(t["main_effects"], effect=e, outcome=o)[s]
    if a == "factorial":
        return row(t["factorial_effects"], effect=e, outcome=o)[s]
    if a == "multivariate":
        return row(t["multivariate"], effect=e)["F" if s == "F_anova_mlm" else s]
    if a == "table2":
        return row(t["table2"], expression=lv)[s]
    if a == "paired":
        return row(t["paired_tests"], effect=e, expression=lv, outcome=o)[s]
    if a == "table4":
        return row(t["table4"], expression=lv)[s]
    if a == "uniqueness":
        return row(t["uniqueness"], expression=e, label=o)[s]
    if a == "pairwise":
        return row(t["expression_pairwise"], outcome=o, a=e, b=lv)[s]
    if a == "correlation":
        return t["correlation"].iloc[0][s]
    raise KeyError(a)


def test_every_reference_value(fixture_results):
    """All values of reference-values.csv (Table 3, all interactions and main effects, the 2 × 2,
    Hotelling, Table 2, Table 4, uniqueness, expression pairwise, correlation) agree to 1e-6
    relative."""
    with open(REFERENCE_CSV, newline="") as f:
        ref = list(csv.DictReader(f))
    assert len(ref) == 1203
    bad = []
    for r in ref:
        want = float(r["value"])
        got = float(_ours(fixture_results, r))
        if not (abs(got - want) <= 1e-6 * abs(want) or abs(got - want) < 1e-12):
            bad.append((r, got))
    assert not bad, bad[:5]


def test_hotelling_equals_statsmodels_manova(fixture_cells, fixture_results):
    """A second library for the multivariate test: statsmodels' MANOVA of the intercept on the
    contrast scores gives the same exact F (all four statistics agree for one hypothesis df)."""
    import pandas as pd
    from statsmodels.multivariate.manova import MANOVA

    from emoface_analysis import FACTORS, factor_means

    cells, design = fixture_cells
    a, b = factor_means(cells, FACTORS["view"], design.mv_outcomes, by_expression=False)
    d = (a - b).reset_index(drop=True)
    m = MANOVA(endog=d.to_numpy(), exog=pd.DataFrame({"const": [1.0] * len(d)}))
    res = m.mv_test().results
    st = res[next(iter(res))]["stat"]
    mv = fixture_results["multivariate"].set_index("effect")
    assert float(st.loc["Hotelling-Lawley trace", "F Value"]) == pytest.approx(mv.loc["view", "F"], rel=1e-9)
    assert float(st.loc["Wilks' lambda", "Pr > F"]) == pytest.approx(mv.loc["view", "p"], rel=1e-7)
